# A forest of tree trunks drawn at random (generate: below), flown offline as gazebo_offline.yaml
# flies the Table VI world: the same vehicle, gains and APF (Table V), the chart planned before
# take-off. Trees, the start, the goals and the duration come from the generator and
# generate.seed (docs/scenario_reference.md, generate).
frame: NED
name: generated_forest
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
  collision_radius_m: 0.2
mission:
  type: apf_offline
  goal_tolerance_m: 0.05
  apf:                # Table V
    k_a: 0.5
    k_r: 0.7
    eta0_m: 2.5
    gamma: 3
  planner:
    dt_s: 0.01
    filter: {mode: quadratic, alpha0: 5.0e-7, rate_per_s: 500, alpha_min: 5.0e-7, alpha_max: 0.5}
estimator:
  enabled: true
  order: 1
  cutoff_radps: 8
  compensate: true
generate:
  world: forest
  seed: 1
