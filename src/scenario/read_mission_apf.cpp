// mission: the forces of the APF missions: the APF gains (eqs. 14-22), the force filter
// (eq. 30), the stuck detector, the local-minimum escape and the map-based repulsion.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {

planning::RepulsiveParams read_repulsive(const Section& s, const planning::RepulsiveParams& base) {
  planning::RepulsiveParams r = base;
  r.k_r = s.number_or("k_r", r.k_r, 0, kBig);
  r.eta0_m = s.number_or("eta0_m", r.eta0_m, 1e-3, 1e3);
  r.gamma = s.integer_or("gamma", r.gamma, 2, 3);
  return r;
}

planning::ApfParams read_apf(const Section& s) {
  planning::ApfParams a;
  a.attractive.k_a = s.number_or("k_a", a.attractive.k_a, 0, kBig);
  a.attractive.switch_distance_m = s.number_or("switch_distance_m", a.attractive.switch_distance_m, 1e-3, 1e3);
  a.repulsive = read_repulsive(s, a.repulsive);
  a.eta_min_m = s.number_or("eta_min_m", a.eta_min_m, 1e-6, 1e3);
  if (!(a.eta_min_m < a.repulsive.eta0_m)) s.fail("eta_min_m", "a distance below eta0_m");
  return a;
}

planning::AlphaSchedule read_filter(const Section& s) {
  planning::AlphaSchedule a = planning::AlphaSchedule::authors_waypoint();
  const std::string mode = s.choice("mode", {"off", "quadratic", "constant"}, "quadratic");
  if (mode == "off") a = planning::AlphaSchedule::off();
  if (mode == "constant") a.mode = planning::AlphaSchedule::Mode::constant;
  a.alpha0 = s.number_or("alpha0", a.alpha0, 1e-12, 1);
  a.rate_per_s = s.number_or("rate_per_s", a.rate_per_s, 0, 1e6);
  a.alpha_min = s.number_or("alpha_min", a.alpha_min, 1e-12, 1);
  a.alpha_max = s.number_or("alpha_max", a.alpha_max, 1e-12, 1);
  if (mode == "constant") a.alpha_min = a.alpha_max = a.alpha0;
  if (a.mode != planning::AlphaSchedule::Mode::off && a.alpha_min > a.alpha_max)
    s.fail("alpha_min", "alpha_min <= alpha_max");
  return a;
}

planning::StuckParams read_stuck(const Section& s) {
  planning::StuckParams p;
  p.min_force = s.number_or("min_force", p.min_force, 0, kBig);
  p.force_hold_s = s.number_or("force_hold_s", p.force_hold_s, 0, 1e4);
  p.window_s = s.number_or("window_s", p.window_s, 1e-3, 1e4);
  p.min_progress_m = s.number_or("min_progress_m", p.min_progress_m, 0, kBig);
  p.active_beyond_m = s.number_or("active_beyond_m", p.active_beyond_m, 0, kBig);
  return p;
}

planning::LocalMinimumParams read_escape(const Section& s, planning::LocalMinimumParams p, bool& escape) {
  escape = s.boolean_or("enabled", true);
  p.vortex_gain = s.number_or("vortex_gain", p.vortex_gain, 1.0, 100);
  p.release_distance_m = s.number_or("release_distance_m", p.release_distance_m, 0, 1e3);
  p.escape_timeout_s = s.number_or("escape_timeout_s", p.escape_timeout_s, 1e-3, 1e5);
  p.probe_distance_m = s.number_or("probe_distance_m", p.probe_distance_m, 0, 100);
  return p;
}

mapping::OnlineApfParams read_online_apf(const Section& s, mapping::OnlineApfParams p) {
  const std::string mode = s.choice("mode", {"normalised_sum", "point_sum", "area_weighted", "nearest"}, "normalised_sum");
  p.mode = mode == "point_sum"       ? mapping::OnlineRepulsionMode::kPointSum
           : mode == "area_weighted" ? mapping::OnlineRepulsionMode::kAreaWeighted
           : mode == "nearest"       ? mapping::OnlineRepulsionMode::kNearest
                                     : mapping::OnlineRepulsionMode::kNormalisedSum;
  p.smoothing_time_constant_s = s.number_or("smoothing_time_constant_s", p.smoothing_time_constant_s, 0, 10);
  p.below_start_m = s.number_or("below_start_m", p.below_start_m, 0, 100);
  p.below_end_m = s.number_or("below_end_m", p.below_end_m, 0, kInf);
  if (p.below_end_m < p.below_start_m) s.fail("below_end_m", "a depth >= below_start_m");
  p.max_force = s.number_or("max_force", p.max_force, 0, kInf);
  p.max_rate_per_s = s.number_or("max_rate_per_s", p.max_rate_per_s, 0, kInf);
  return p;
}

}  // namespace geoflight::scenario::detail
