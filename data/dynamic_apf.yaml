# End of section VI-A, the dynamic APF: the APF force is used directly as the desired
# velocity, integrated into the desired position and differenced into the desired
# acceleration, one planner step every T_s = 0.01 s inside the loop. Table II obstacles,
# k_a = 0.8, k_r = 0.03 (fig. 24), Table III gains, ideal actuators as in Simulink (u_T and tau
# applied as commanded). With --set plant.actuators=rotors the ArDrone's rotors fly it and v_d
# is shaped within the vehicle's acceleration, jerk and snap bounds (mission.limits).
frame: NED
name: dynamic_apf
vehicle:
  layout: x
  mass_kg: 1.52
plant:
  actuators: ideal
controller:           # Table III
  K_p: [70, 70, 70]
  K_v: [6, 6, 6]
  K_R: [10, 10, 1.5]
  K_omega: [4, 5.2, 1.8]
simulator:
  dt_s: 0.001
  duration_s: 60
  collision_radius_m: 0.15
start:
  position_m: [0, 0, 0]
mission:
  type: apf_dynamic
  goal_tolerance_m: 0.05
  goals:
    - [10, 10, -10]
  apf:
    k_a: 0.8
    k_r: 0.03
    eta0_m: 2.5
    gamma: 3
  planner:
    dt_s: 0.01
    filter: {mode: quadratic, alpha0: 5.0e-7, rate_per_s: 50, alpha_min: 5.0e-7, alpha_max: 0.005}
obstacles:            # Table II
  - {name: obs_1, type: cylinder, center_m: [4.5, 5], radius_m: 0.3, height_m: 10}
  - {name: obs_2, type: cylinder, center_m: [2, 2], radius_m: 0.2, height_m: 3}
