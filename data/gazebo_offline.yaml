# Section VII-A, the Gazebo offline APF: the Table VI world, APF gains of Table V, controller
# gains of Table IV, the ROS loop rates (outer 100 Hz, inner 1 kHz), and the vehicle as
# Gazebo had it: 1.6335 kg while the controller is told 1.52 kg. Where the paper lived with
# the 0.19 m sag, the momentum estimator here compensates it.
# The paper's "all points" run (figs. 31-32: the repulsion summed over every surface point of
# each obstacle, k_r = 0.05):
#   --set mission.apf.repulsion=all_points --set mission.apf.k_r=0.05
frame: NED
name: gazebo_offline
vehicle:
  layout: x
  mass_kg: 1.52
plant:
  mass_kg: 1.6335
controller:           # Table IV
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
  outer_rate_hz: 100
  inner_rate_hz: 1000
simulator:
  dt_s: 0.001
  duration_s: 60
  collision_radius_m: 0.2
start:
  position_m: [0, 0, 0]
mission:
  type: apf_offline
  goal_tolerance_m: 0.05
  goals:
    - [10, 10, -10]
  apf:                # Table V
    k_a: 0.5
    k_r: 0.7
    eta0_m: 2.5
    gamma: 3
  planner:
    dt_s: 0.01
    filter: {mode: quadratic, alpha0: 5.0e-7, rate_per_s: 500, alpha_min: 5.0e-7, alpha_max: 0.5}
obstacles:            # Table VI
  - {name: obs_1, type: cylinder, center_m: [3, 3], radius_m: 0.7, height_m: 3}
  - {name: obs_2, type: cylinder, center_m: [5, 5.5], radius_m: 0.5, height_m: 7}
  - {name: obs_3, type: cylinder, center_m: [8, 8], radius_m: 0.2, height_m: 10}
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
