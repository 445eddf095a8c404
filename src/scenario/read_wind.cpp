// wind: the wind field (mean, gusts, Dryden turbulence); aerodynamics: the vehicle's rotor
// drag, body drag and ground effect. Both off when absent (docs/aerodynamics.md).

#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

sim::DrydenParams read_turbulence(const Section& t, const sim::WindParams& w, std::uint64_t scenario_seed) {
  sim::DrydenParams d;
  d.enabled = true;
  (void)t.choice("model", {"dryden"}, "dryden");
  const std::string i = t.choice("intensity", {"light", "moderate", "severe"}, nullptr);
  d.intensity = i == "light" ? sim::TurbulenceIntensity::kLight
                : i == "moderate" ? sim::TurbulenceIntensity::kModerate
                                  : sim::TurbulenceIntensity::kSevere;
  d.altitude_m = t.number("altitude_m", 3.048, 304.8);
  const double mean_horizontal = w.mean_mps.head<2>().norm();
  if (!t.has("airspeed_mps") && mean_horizontal < 0.1)
    t.fail("airspeed_mps", "the speed the frozen turbulence passes the vehicle at, m/s (required without a horizontal mean wind)");
  d.airspeed_mps = t.number_or("airspeed_mps", mean_horizontal, 0.1, 100);
  d.seed = static_cast<std::uint64_t>(t.number_or("seed", static_cast<double>(scenario_seed), 0, 9.007199254740992e15));
  return d;
}

}  // namespace

void read_wind(const Section& top, Scenario& sc) {
  const std::optional<Section> s = top.optional_child("wind");
  if (!s) return;
  sim::WindParams& w = sc.wind;
  w.mean_mps = s->vec3_or("mean_mps", Eigen::Vector3d::Zero(), -100, 100);
  check_valid(*s, "mean_mps", w, "wind");
  w.profile_reference_height_m = s->number_or("profile_reference_height_m", 0.0, 0, 1e4);
  w.roughness_length_m = s->number_or("roughness_length_m", w.roughness_length_m, 1e-6, 10);
  check_valid(*s, "profile_reference_height_m", w, "wind");
  const std::vector<Section> gusts = s->list("gusts");
  if (gusts.size() > static_cast<std::size_t>(sim::WindParams::kMaxGusts)) s->fail("gusts", "at most 8 gusts");
  for (const Section& g : gusts) {
    sim::GustParams& p = w.gusts[static_cast<std::size_t>(w.gust_count++)];
    p.start_s = g.number_or("start_s", 0.0, 0, 1e6);
    p.duration_s = g.number("duration_s", 1e-3, 1e6);
    p.amplitude_mps = g.vec3("amplitude_mps", -100, 100);
    g.finish();
  }
  w.update_rate_hz = s->number_or("update_rate_hz", w.update_rate_hz, 0, 1e6);
  if (const std::optional<Section> t = s->optional_child("turbulence")) {
    w.dryden = read_turbulence(*t, w, sc.seed);
    t->finish();
  }
  check_valid(*s, "mean_mps", w, "wind");
  s->finish();
}

void read_aerodynamics(const Section& top, Scenario& sc) {
  const std::optional<Section> s = top.optional_child("aerodynamics");
  if (!s) return;
  sim::AeroParams& a = sc.aerodynamics;
  a.rotor_drag_Ns_per_m_rad = s->number_or("rotor_drag_Ns_per_m_rad", 0.0, 0, 1);
  a.body_drag_Ns2pm2 = s->vec3_or("body_drag_Ns2pm2", Eigen::Vector3d::Zero(), 0, 100);
  if (const std::optional<Section> g = s->optional_child("ground_effect")) {
    a.ground_effect_rotor_radius_m = g->number("rotor_radius_m", 1e-3, 10);
    a.ground_effect_min_height_radii = g->number_or("min_height_radii", a.ground_effect_min_height_radii, 0.2500001, 100);
    g->finish();
  }
  check_valid(*s, "rotor_drag_Ns_per_m_rad", a, "aerodynamics");
  s->finish();
}

}  // namespace geoflight::scenario::detail
