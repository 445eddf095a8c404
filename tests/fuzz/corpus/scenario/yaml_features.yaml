%YAML 1.2
---
frame: &f NED
name: "quoted \u00e9 name"
vehicle: &v {mass_kg: 1.52, inertia_kgm2: [0.0347563, 0, 0, 0, 0.0458929, 0, 0, 0, 0.0977]}
plant: *v
controller: {K_p: !!seq [6, 6, 6]}
simulator: {dt_s: 1e-3, ground: true, motor_dynamics: false}
mission:
  type: waypoints
  waypoints: [{t_s: 0, position_m: [0, 0, 0]}, {t_s: .inf, position_m: [1, 1, -1]}]
log: {rate_hz: 0x64}
? complex key
: |
  literal
  block
...
