// controller: the geometric controller's gains, loop rates and guards.

#include <utility>

#include "section_readers.hpp"

namespace geoflight::scenario::detail {

control::ControllerParams read_controller(const Section& c, control::ControllerParams cp) {
  // The gains' one range check is the controller's own (ControllerParams::validate()).
  const std::pair<const char*, Eigen::Vector3d*> gains[] = {
      {"K_p", &cp.gains.K_p}, {"K_v", &cp.gains.K_v}, {"K_R", &cp.gains.K_R}, {"K_omega", &cp.gains.K_omega}};
  for (const auto& [key, gain] : gains) {
    *gain = c.vec3_or(key, *gain, -kInf, kInf);
    check_valid(c, key, cp, "controller");
  }
  cp.outer_rate_hz = c.number_or("outer_rate_hz", cp.outer_rate_hz, 1, 1e5);
  cp.inner_rate_hz = c.number_or("inner_rate_hz", cp.inner_rate_hz, 1, 1e5);
  cp.max_approach_speed_mps = c.number_or("max_approach_speed_mps", cp.max_approach_speed_mps, 1e-3, 1e3);
  cp.max_velocity_error_mps = c.number_or("max_velocity_error_mps", cp.max_velocity_error_mps, 1e-3, 1e4);
  cp.max_approach_accel_mps2 = c.number_or("max_approach_accel_mps2", cp.max_approach_accel_mps2, 0, 1e3);
  cp.max_tilt_rad = c.number_or("max_tilt_deg", cp.max_tilt_rad / kDeg, 1, 89) * kDeg;
  return cp;
}

Scenario::Precision read_controller_precision(const Section& c) {
  return c.choice("precision", {"double", "float"}, "double") == "float" ? Scenario::Precision::kFloat
                                                                          : Scenario::Precision::kDouble;
}

void check_controller_rates(const Section& top, const Scenario& sc) {
  for (const char* key : {"outer_rate_hz", "inner_rate_hz"}) {
    const double rate = std::string(key) == "outer_rate_hz" ? sc.controller.outer_rate_hz : sc.controller.inner_rate_hz;
    const double ratio = 1.0 / (rate * sc.sim.dt_s);
    if (std::abs(ratio - std::round(ratio)) <= 1e-9 && std::round(ratio) >= 1) continue;
    // Report the key the file gave: the rate, or else the step that does not fit the default rate.
    const std::optional<Section> c = top.optional_child("controller");
    if (c && c->has(key)) c->fail(key, "a rate that divides the simulator rate 1/dt_s evenly");
    top.child("simulator").fail("dt_s", std::string("a step whose rate 1/dt_s the controller's ") + key + " divides evenly");
  }
}

}  // namespace geoflight::scenario::detail
