# The paper's mass run (section VII-B, figs. 45-48): the controller is told 1.52 kg, the
# vehicle really weighs 1.6335 kg (REFERENCE.md section 1). It takes off and hovers 2 m above
# the start with Table IV gains while the r = 1 momentum estimator (K_1 = 8) watches f_e;
# eq. (27) turns f_ez into the true mass. No compensation: the vehicle hangs
# (m_true - m) g / k_p = 0.186 m below its set-point, as in the paper's fig. 47.
# --set estimator.compensate=true removes that error; --set estimator.adapt_mass=true feeds
# the converged mass back into the controller instead.
frame: NED
name: mass_estimation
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
simulator:
  dt_s: 0.001
  duration_s: 30
start:
  position_m: [0, 0, 0]
mission:
  type: waypoints
  # Uncompensated, the vehicle settles 0.186 m low: the goal counts as reached within 0.25 m.
  goal_tolerance_m: 0.25
  waypoints:
    - {t_s: 0, position_m: [0, 0, 0]}
    - {t_s: 5, position_m: [0, 0, -2]}
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8      # K_1 = 8, the authors' gain
  compensate: false
  adapt_mass: false
