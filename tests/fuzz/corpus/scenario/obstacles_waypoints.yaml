frame: NED
name: obstacles_waypoints
vehicle:
  layout: x
  mass_kg: 1.52
  inertia_kgm2: [0.0347563, 0.0458929, 0.0977]
  rotor: {arm_length_m: 0.09, c_T: 8.54858e-6, speed_max_radps: 838}
plant:
  mass_kg: 1.7
controller:
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
  outer_rate_hz: 500
  inner_rate_hz: 1000
  max_tilt_deg: 45
simulator: {dt_s: 0.001, duration_s: 10, ground: true, motor_dynamics: false, collision_radius_m: 0.25, seed: 7}
start: {position_m: [0, 0, -1], velocity_mps: [0, 0, 0], roll_pitch_yaw_deg: [0, 0, 10], omega_radps: [0, 0, 0]}
mission:
  type: waypoints
  yaw_deg: 5
  waypoints:
    - {t_s: 0, position_m: [0, 0, -1]}
    - {t_s: 5, position_m: [2, 0, -2], yaw_deg: 30}
    - {t_s: 9, position_m: [4, 1, -2]}
obstacles:
  - {name: pole, type: cylinder, center_m: [2, 3], radius_m: 0.3, height_m: 5, base_z_m: 0, apf: {k_r: 1, eta0_m: 1.5, gamma: 2}}
  - {name: crate, type: box, center_m: [6, -3, -1], size_m: [1, 1, 2], yaw_pitch_roll_deg: [30, 0, 0]}
  - {name: cube, type: mesh, file: meshes/unit_cube.stl, position_m: [8, 8, -0.5], scale: 0.5}
  - {name: building, type: mesh, file: meshes/l_building.obj, position_m: [-8, 8, 0], yaw_pitch_roll_deg: [90, 0, 0]}
disturbances:
  - {type: constant, start_s: 2, end_s: 4, force_N: [1, 0, 0], torque_Nm: [0, 0, 0.01]}
  - {type: sinusoid, force_N: [0.5, 0.5, 0], frequency_hz: 0.5, phase_deg: 90}
  - {type: wind_drag, wind_mps: [3, 0, 0], drag_coefficient_Ns2pm2: 0.05}
estimator: {enabled: true, order: 2, cutoff_radps: 8, compensate: true, adapt_mass: true}
log: {rate_hz: 50}
