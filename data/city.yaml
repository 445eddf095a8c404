# Section VII-B, the online APF in test_city: no prior map. The planar lidar of Table VII
# (40 Hz, 720 beams, 0.25-30 m, 0.01 m, sigma 0.01 m, mounted 0.0455 m under the body, upside
# down) scans the true world; an OctoMap (0.1 m) is built in flight; the dynamic APF is driven
# by the map's voxels (k_r 0.05, eta_0 5.5, the paper's values; k_a 0.5). Goals at 1 m of
# altitude: (0,0) -> (20,-15) -> (20,-13) -> (30,-13). The paper's run stalled in a local
# minimum in front of the gas station between the last two goals; here the vortex-field escape
# takes the vehicle round it. --set mission.escape.enabled=false reproduces the stall.
frame: NED
name: city
vehicle:
  layout: x
  mass_kg: 1.52
plant:
  mass_kg: 1.6335       # Gazebo's ArDrone; the estimator compensates the difference
controller:             # Table IV
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
  outer_rate_hz: 100
  inner_rate_hz: 1000
simulator:
  dt_s: 0.001
  duration_s: 150
  collision_radius_m: 0.25
start:
  position_m: [0, 0, 0]
mission:
  type: apf_online
  goal_tolerance_m: 0.1
  goals:
    - [0, 0, -1]
    - [20, -15, -1]
    - [20, -13, -1]
    - [30, -13, -1]
  apf:
    k_a: 0.5
    k_r: 0.05
    eta0_m: 5.5
    gamma: 3
  planner:
    dt_s: 0.01
    max_speed_mps: 1.5
  online:
    mode: normalised_sum
    smoothing_time_constant_s: 0.05
  escape:
    enabled: true
lidar:                  # Table VII
  rate_hz: 40
  beams_per_layer: 720
  range_min_m: 0.25
  range_max_m: 30
  resolution_m: 0.01
  noise_sigma_m: 0.01
  mount_position_m: [0, 0, 0.0455]
  upside_down: true
map:
  resolution_m: 0.1
  clear_range_m: 6
  clear_every_n_scans: 4
  ground_clearance_m: 0.15
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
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
