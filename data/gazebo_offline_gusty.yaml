# gazebo_offline.yaml in gusty air (issue 21): the same world, APF, gains and heavier plant,
# with a 2 m/s mean wind from the west (blowing east, across the diagonal path), two 1-cosine
# gusts of 3 m/s (one across the path, one against it), the ArDrone's rotor drag (RotorS) and
# body drag (RotorPy's coefficients). The estimator compensates the sag and the air alike.
frame: NED
name: gazebo_offline_gusty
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
wind:
  mean_mps: [0, 2, 0]
  gusts:
    - {start_s: 6, duration_s: 2, amplitude_mps: [-2.1, 2.1, 0]}
    - {start_s: 14, duration_s: 3, amplitude_mps: [-2.1, -2.1, 0]}
aerodynamics:
  rotor_drag_Ns_per_m_rad: 8.06428e-5
  body_drag_Ns2pm2: [0.005, 0.005, 0.01]
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
