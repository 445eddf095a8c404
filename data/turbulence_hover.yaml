# Beyond the paper (issue 21): hovering at 10 m of altitude in a 5 m/s mean wind with
# moderate Dryden turbulence (MIL-F-8785C low-altitude model, W20 = 30 kt: sigma_u = sigma_v
# = 2.9 m/s, sigma_w = 1.5 m/s, L_u = L_v = 67 m, L_w = 10 m), carried past the vehicle at
# the mean wind's 5 m/s. The ArDrone's rotor drag (RotorS) and body drag (RotorPy's
# coefficients) turn the air-relative velocity into force and torque; the r = 1 momentum
# estimator (Butterworth, 8 rad/s) measures their sum as f_e, tau_e and the controller
# compensates it. turbulence_hover_uncompensated.yaml flies the same air without compensation.
frame: NED
name: turbulence_hover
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
  duration_s: 60
  seed: 21
start:
  position_m: [0, 0, -10]
mission:
  type: waypoints
  goal_tolerance_m: 1.0
  stop_when_done: false
  waypoints:
    - {t_s: 0, position_m: [0, 0, -10]}
    - {t_s: 1, position_m: [0, 0, -10]}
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
