# The paper's first simulation (section VI): from rest on the ground at [0, 0, 0] to
# [10, 10] at 10 m of altitude along a minimum-jerk reference, Table I gains, the ArDrone.
# Simulink flew a perfect model, so the plant is the vehicle the controller is told about.
frame: NED            # x north, y east, z down: 10 m of altitude is z = -10
name: free_flight
vehicle:
  layout: x           # the ArDrone (REFERENCE.md section 1)
  mass_kg: 1.52
  inertia_kgm2: [0.0347563, 0.0458929, 0.0977]
  gravity_mps2: 9.81
controller:           # Table I
  K_p: [6, 6, 6]
  K_v: [4.7, 4.7, 4.7]
  K_R: [2, 2.3, 0.15]
  K_omega: [0.4, 0.52, 0.18]
  outer_rate_hz: 1000
  inner_rate_hz: 1000
simulator:
  dt_s: 0.001
  duration_s: 25
  ground: true
  motor_dynamics: true
start:
  position_m: [0, 0, 0]
mission:
  type: waypoints
  goal_tolerance_m: 0.01
  waypoints:
    - {t_s: 0, position_m: [0, 0, 0], yaw_deg: 0}
    - {t_s: 15, position_m: [10, 10, -10], yaw_deg: 0}
log:
  rate_hz: 100
