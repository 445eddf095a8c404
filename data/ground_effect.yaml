# Beyond the paper (issue 21): a take-off to 1 m, a hover and a landing with ground effect
# on the thrust (Cheeseman and Bennett: T_IGE / T_OGE = 1 / (1 - (r / 4h)^2), rotor radius
# r = 0.1 m, held below h = 0.5 r, where it is 4/3) and the ArDrone's rotor drag. Near the
# ground the rotors give up to a third more thrust than the controller's model knows; the
# log's f_aero_z_N shows it and the estimator's f_e_hat_z_N follows it once airborne.
frame: NED
name: ground_effect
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
  duration_s: 14
  ground: true
start:
  position_m: [0, 0, 0]
mission:
  type: waypoints
  goal_tolerance_m: 0.05
  stop_when_done: false  # ends 2 s after touch-down (on the ground the estimator restarts)
  waypoints:
    - {t_s: 0, position_m: [0, 0, 0]}
    - {t_s: 4, position_m: [0, 0, -1]}
    - {t_s: 5, position_m: [0, 0, -1]}
    - {t_s: 7, position_m: [0, 0, -1]}
    - {t_s: 8, position_m: [0, 0, -1]}
    - {t_s: 12, position_m: [0, 0, 0]}
aerodynamics:
  rotor_drag_Ns_per_m_rad: 8.06428e-5
  ground_effect: {rotor_radius_m: 0.1, min_height_radii: 0.5}
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
