# The Gazebo scenario of the paper's ROS runs (section VII, Table VI): three vertical
# cylinders standing on the ground (NED: a cylinder of height h spans z in [-h, 0]).
# Start [0, 0, 0], goal [10, 10] at 10 m of altitude: the straight line passes 0.7 m over
# obs_1 (it climbs over it) and below the tops of obs_2 and obs_3 (it goes round them).
obstacles:
  - {name: obs_1, type: cylinder, center_m: [3, 3], radius_m: 0.7, height_m: 3}
  - {name: obs_2, type: cylinder, center_m: [5, 5.5], radius_m: 0.5, height_m: 7}
  - {name: obs_3, type: cylinder, center_m: [8, 8], radius_m: 0.2, height_m: 10}
