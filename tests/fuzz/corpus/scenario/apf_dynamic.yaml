frame: NED
mission:
  type: apf_dynamic
  goals:
    - [5, 5, -2]
  planner: {dt_s: 0.01, filter: {mode: constant, alpha0: 0.5}}
obstacles:
  - type: box
    center_m: [2.5, 2.5, -2]
    size_m: [0.5, 0.5, 4]
start: {position_m: [0, 0, -2]}
