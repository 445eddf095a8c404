# Beyond the paper (issue 21): a waypoint flight at 10 m of altitude (20 m north, 20 m east,
# then back to the start, at up to 3.5 m/s) in a 5 m/s mean wind with moderate Dryden turbulence
# (MIL-F-8785C low-altitude model at 10 m, W20 = 30 kt; carried past at the mean wind's
# 5 m/s), the ArDrone's rotor drag and body drag, and the r = 1 estimator (8 rad/s)
# compensating what it measures. turbulence_waypoints_uncompensated.yaml: the same without
# compensation.
frame: NED
name: turbulence_waypoints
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
  duration_s: 50
  seed: 2021
start:
  position_m: [0, 0, -10]
mission:
  type: waypoints
  goal_tolerance_m: 1.0
  stop_when_done: false
  waypoints:
    - {t_s: 0, position_m: [0, 0, -10]}
    - {t_s: 15, position_m: [20, 0, -10]}
    - {t_s: 25, position_m: [20, 20, -10]}
    - {t_s: 40, position_m: [0, 0, -10]}
wind:
  mean_mps: [5, 0, 0]
  turbulence: {model: dryden, intensity: moderate, altitude_m: 10}
aerodynamics:
  rotor_drag_Ns_per_m_rad: 8.06428e-5
  body_drag_Ns2pm2: [0.005, 0.005, 0.01]
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
