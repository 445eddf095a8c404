# Section VI-A, the Simulink offline APF: the obstacles of Table II are known in advance; the
# APF is integrated offline (q <- q + F T_s, T_s = 0.01 s) into timed waypoints, the force is
# filtered by eq. (30) with the authors' time-varying alpha, a minimum-jerk trajectory is
# fitted through the waypoints, and the geometric controller (Table III gains) flies it.
# Simulink flew a perfect model: ideal motors.
# The paper's variations are overrides of this file:
#   --set mission.apf.eta0_m=0.5   (fig. 17-19)     --set mission.apf.k_a=3.8  (fig. 20-21)
#   --set mission.apf.k_a=3.8 --set mission.apf.eta0_m=6.5   (fig. 22-23)
#   --set mission.planner.filter.mode=off   (fig. 10-12: the unfiltered first run)
frame: NED
name: simulink_offline
vehicle:
  layout: x
  mass_kg: 1.52
controller:           # Table III
  K_p: [70, 70, 70]
  K_v: [6, 6, 6]
  K_R: [10, 10, 1.5]
  K_omega: [4, 5.2, 1.8]
simulator:
  dt_s: 0.001
  duration_s: 45
  motor_dynamics: false
  collision_radius_m: 0.15
start:
  position_m: [0, 0, 0]
mission:
  type: apf_offline
  goal_tolerance_m: 0.05
  goals:
    - [10, 10, -10]
  apf:
    k_a: 0.8
    k_r: 0.8
    eta0_m: 2.5
    gamma: 3
  planner:
    dt_s: 0.01
    filter: {mode: quadratic, alpha0: 5.0e-7, rate_per_s: 500, alpha_min: 5.0e-7, alpha_max: 0.5}
obstacles:            # Table II: vertical cylinders standing on the ground
  - {name: obs_1, type: cylinder, center_m: [4.5, 5], radius_m: 0.3, height_m: 10}
  - {name: obs_2, type: cylinder, center_m: [2, 2], radius_m: 0.2, height_m: 3}
