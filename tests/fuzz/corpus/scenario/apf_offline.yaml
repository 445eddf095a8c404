frame: NED
name: apf_offline
vehicle:
  layout: plus
  rotors:
    - {angle_deg: 0, spin_direction: -1}
    - {angle_deg: 90, spin_direction: 1}
    - {angle_deg: 180, spin_direction: -1}
    - {angle_deg: 270, spin_direction: 1, spin_up_time_constant_s: 0.01, spin_down_time_constant_s: 0.02}
simulator: {duration_s: 30}
start: {position_m: [0, 0, -2]}
mission:
  type: apf_offline
  goal_tolerance_m: 0.1
  goals: [[10, 0, -2], [10, 10, -3]]
  apf: {k_a: 1, switch_distance_m: 1, k_r: 2, eta0_m: 2, gamma: 2, eta_min_m: 0.05}
  planner:
    dt_s: 0.01
    max_speed_mps: 2
    max_time_s: 100
    filter: {mode: quadratic, alpha0: 0.01, rate_per_s: 0.5, alpha_min: 0.001, alpha_max: 1}
    stuck: {min_force: 0.01, force_hold_s: 1, window_s: 2, min_progress_m: 0.1, active_beyond_m: 0.5}
obstacles:
  - {type: cylinder, center_m: [5, 0.2], radius_m: 0.5, height_m: 10}
