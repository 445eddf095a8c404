# Section VI-A, the Simulink offline APF: the obstacles of Table II are known in advance; the
# APF is integrated offline (q <- q + F T_s, T_s = 0.01 s) into timed waypoints, the force is
# filtered by eq. (30) with the authors' time-varying alpha, a minimum-jerk trajectory is
# fitted through the waypoints, and the geometric controller (Table III gains) flies it.
# Simulink applied u_T and tau straight to the rigid body: plant.actuators is ideal here.
# The paper's variations are overrides of this file, each with the gains the paper used:
#   --set mission.apf.eta0_m=0.5                                  (figs. 17-19)
#   --set mission.apf.k_a=3.8                                     (figs. 20-21)
#   --set mission.apf.k_a=3.8 --set mission.apf.eta0_m=6.5        (figs. 22-23)
#   --set mission.planner.filter.mode=off --set controller.K_p=[6,6,6] --set controller.K_v=[4.7,4.7,4.7]
#     --set controller.K_R=[2,2.3,0.15] --set controller.K_omega=[0.4,0.52,0.18]
#                                          (figs. 10-12: the unfiltered first run, Table I gains)
# and with the ArDrone's rotors instead: --set plant.actuators=rotors (the references are then
# re-timed into the vehicle's limits, mission.limits).
frame: NED
name: simulink_offline
vehicle:
  layout: x
  mass_kg: 1.52
plant:
  actuators: ideal    # the wrench as commanded: no rotor limits, no motor lag
controller:           # Table III
  K_p: [70, 70, 70]
  K_v: [6, 6, 6]
  K_R: [10, 10, 1.5]
  K_omega: [4, 5.2, 1.8]
simulator:
  dt_s: 0.001
  duration_s: 45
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
