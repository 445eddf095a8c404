# A city in the spirit of the Gazebo world test_city (REFERENCE.md section 3), NED, ground
# z = 0. Mission: (0, 0, -1) -> (20, -15, -1) -> (20, -13, -1) -> (30, -13, -1) with k_a 0.5,
# k_r 0.05, eta_0 5.5. Nothing lies within 2.5 m of a goal. The gas station's shop stands
# square across the line from (20, -13) to (30, -13), centred on it, so the pure APF settles
# in front of its west face as the paper's run did (fig. 43); the way round is open on both
# sides: 6.5 m to the north (nothing until the houses at y = 14), and a 2.8 m passage to the
# south between the shop and the canopy's pillars (the canopy itself is 4.5 m up).
obstacles:
  # Houses with pitched roofs (data/meshes/city_house.obj: 6 x 5 m, ridge at 4.6 m).
  - {name: house_1, type: mesh, file: meshes/city_house.obj, position_m: [13, 16, 0], yaw_pitch_roll_deg: [0, 0, 0]}
  - {name: house_2, type: mesh, file: meshes/city_house.obj, position_m: [0, 15, 0], yaw_pitch_roll_deg: [90, 0, 0]}
  - {name: house_3, type: mesh, file: meshes/city_house.obj, position_m: [-8, 14, 0], yaw_pitch_roll_deg: [90, 0, 0]}
  # Fast food (5 x 7 m, 4 m tall) and its dumpster against the west wall.
  - {name: fast_food, type: mesh, file: meshes/city_fast_food.obj, position_m: [-5, -13, 0]}
  - {name: dumpster, type: mesh, file: meshes/city_dumpster.obj, position_m: [-8.6, -11.9, 0], yaw_pitch_roll_deg: [90, 0, 0]}
  # Gas station rotated -90 deg: shop x in [23, 27], y in [-16, -10]; canopy on pillars south of it.
  - {name: gas_station, type: mesh, file: meshes/city_gas_station.obj, position_m: [25, -13, 0], yaw_pitch_roll_deg: [-90, 0, 0]}
  # Six parking blocks (jersey-barrier size, 0.6 x 1.5 x 0.8 m: taller than the map's 0.15 m
  # ground band, so the lidar can map them).
  - {name: parking_1, type: box, center_m: [-5, 0, -0.4], size_m: [0.6, 1.5, 0.8]}
  - {name: parking_2, type: box, center_m: [-4, 0, -0.4], size_m: [0.6, 1.5, 0.8]}
  - {name: parking_3, type: box, center_m: [-5, 2.5, -0.4], size_m: [0.6, 1.5, 0.8]}
  - {name: parking_4, type: box, center_m: [-4, 2.5, -0.4], size_m: [0.6, 1.5, 0.8]}
  - {name: parking_5, type: box, center_m: [-5, -2.5, -0.4], size_m: [0.6, 1.5, 0.8]}
  - {name: parking_6, type: box, center_m: [-4, -2.5, -0.4], size_m: [0.6, 1.5, 0.8]}
  # Two walls 7.5 x 0.2 x 2.8 m rotated -90 deg (their long side along y).
  - {name: wall_1, type: box, center_m: [-16, -16, -1.4], size_m: [7.5, 0.2, 2.8], yaw_pitch_roll_deg: [-90, 0, 0]}
  - {name: wall_2, type: box, center_m: [-12.15, -19.7, -1.4], size_m: [7.5, 0.2, 2.8], yaw_pitch_roll_deg: [-90, 0, 0]}
