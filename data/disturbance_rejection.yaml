# Beyond the paper: a hovering vehicle under a constant external force and torque, then a
# step in both at t = 10 s. The r = 3 momentum estimator (Butterworth, 10 rad/s) estimates
# the wrench and the controller compensates it (f_e_hat in the thrust vector, tau_e_hat in
# the torque), so the steady position error goes to zero without an integrator.
frame: NED
name: disturbance_rejection
vehicle:
  layout: x
  mass_kg: 1.52
controller:           # Table I
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
simulator:
  dt_s: 0.001
  duration_s: 25
  ground: false
start:
  position_m: [0, 0, -3]
mission:
  type: waypoints
  goal_tolerance_m: 0.001
  waypoints:
    - {t_s: 0, position_m: [0, 0, -3]}
    - {t_s: 2, position_m: [0, 0, -3]}
disturbances:
  - {type: constant, force_N: [0.8, -0.5, 0.6], torque_Nm: [0.01, -0.015, 0.005]}
  - {type: constant, start_s: 10, force_N: [-1.2, 0.7, -0.4], torque_Nm: [-0.02, 0.01, 0.01]}
estimator:
  enabled: true
  order: 3
  cutoff_radps: 10
  compensate: true
