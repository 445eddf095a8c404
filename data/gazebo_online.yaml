# Section VII-B, the online APF in the Gazebo world of Table VI: k_a 0.5, k_r 0.07 (eta_0
# 2.5), no prior map; lidar of Table VII, OctoMap at 0.1 m, from the ground at [0, 0, 0] to
# [10, 10] at 10 m of altitude.
frame: NED
name: gazebo_online
vehicle:
  layout: x
  mass_kg: 1.52
plant:
  mass_kg: 1.6335
controller:             # Table IV
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
  outer_rate_hz: 100
  inner_rate_hz: 1000
simulator:
  dt_s: 0.001
  duration_s: 80
  collision_radius_m: 0.25
start:
  position_m: [0, 0, 0]
mission:
  type: apf_online
  goal_tolerance_m: 0.1
  goals:
    - [10, 10, -10]
  apf:
    k_a: 0.5
    k_r: 0.07
    eta0_m: 2.5
    gamma: 3
  planner:
    dt_s: 0.01
    max_speed_mps: 1.5
  escape:
    enabled: true
lidar:
  rate_hz: 40
  beams_per_layer: 720
map:
  resolution_m: 0.1
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
obstacles:
  - {name: obs_1, type: cylinder, center_m: [3, 3], radius_m: 0.7, height_m: 3}
  - {name: obs_2, type: cylinder, center_m: [5, 5.5], radius_m: 0.5, height_m: 7}
  - {name: obs_3, type: cylinder, center_m: [8, 8], radius_m: 0.2, height_m: 10}
