# A city drawn at random instead of written out (generate: below), flown as city.yaml flies
# test_city: the same vehicle, gains, lidar, map and online APF. Obstacles (boxes, towers and
# the shipped meshes), the start on the ground, the goals and the duration come from the
# generator and generate.seed; every seed is another city, connected and with its goals in free
# space (docs/scenario_reference.md, generate). See the city drawn and flown:
#   uav_sim -s generated_city.yaml --set generate.seed=7 --write-scenario out/scenario.yaml
frame: NED
name: generated_city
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
  collision_radius_m: 0.25
mission:
  type: apf_online
  goal_tolerance_m: 0.1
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
generate:
  world: city
  seed: 1
