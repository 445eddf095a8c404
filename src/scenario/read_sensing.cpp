// lidar:, altimeter: and map: what an apf_online vehicle senses and the map it builds.

#include "section_readers.hpp"

namespace geoflight::scenario::detail {
namespace {

sensors::LidarParams read_lidar(const Section& l, sensors::LidarParams p) {
  p.rate_hz = l.number_or("rate_hz", p.rate_hz, 0.1, 1000);
  p.beams_per_layer = l.integer_or("beams_per_layer", p.beams_per_layer, 1, 100000);
  const std::vector<double> layers = l.numbers_or("layers_deg", 1, 128, {0.0});
  p.layer_elevations_rad.clear();
  for (double d : layers) {
    if (std::abs(d) >= 90) l.fail("layers_deg", "elevations strictly between -90 and 90 deg");
    p.layer_elevations_rad.push_back(d * kDeg);
  }
  p.range_min_m = l.number_or("range_min_m", p.range_min_m, 0, 1e4);
  p.range_max_m = l.number_or("range_max_m", p.range_max_m, 1e-3, 1e4);
  if (!(p.range_max_m > p.range_min_m)) l.fail("range_max_m", "a range above range_min_m");
  p.resolution_m = l.number_or("resolution_m", p.resolution_m, 0, 10);
  p.noise_sigma_m = l.number_or("noise_sigma_m", p.noise_sigma_m, 0, 10);
  p.mount.translation_body_m = l.vec3_or("mount_position_m", p.mount.translation_body_m, -10, 10);
  if (!l.boolean_or("upside_down", true)) p.mount.R_sensor_to_body = Eigen::Matrix3d::Identity();
  return p;
}

/// The downward cone of the ArDrone's altimeter; `enabled` its on/off switch.
sensors::LidarParams read_altimeter(const Section& a, const sensors::LidarParams& base, bool& enabled) {
  enabled = a.boolean_or("enabled", enabled);
  const double rate_hz = a.number_or("rate_hz", base.rate_hz, 0.1, 1000);
  const double half_cone_deg = a.number_or("half_cone_deg", kAltimeterHalfConeDeg, 0.1, 80);
  const double range_max_m = a.number_or("range_max_m", base.range_max_m, 0.1, 100);
  const double noise_sigma_m = a.number_or("noise_sigma_m", base.noise_sigma_m, 0, 10);
  sensors::LidarParams p = sensors::LidarParams::downward_cone(half_cone_deg * kDeg, 2, 8, range_max_m);
  p.rate_hz = rate_hz;
  p.noise_sigma_m = noise_sigma_m;
  return p;
}

mapping::OccupancyMapParams read_map(const Section& m, mapping::OccupancyMapParams p) {
  p.resolution_m = m.number_or("resolution_m", p.resolution_m, 0.01, 10);
  p.insert_max_range_m = m.number_or("insert_max_range_m", p.insert_max_range_m, 0.1, 1e4);
  p.clear_range_m = m.number_or("clear_range_m", p.clear_range_m, 0, 1e4);
  p.clear_every_n_scans = m.integer_or("clear_every_n_scans", p.clear_every_n_scans, 0, 100000);
  p.ground_clearance_m = m.number_or("ground_clearance_m", p.ground_clearance_m, 0, 100);
  // OctoMap's sensor model: a hit adds logit(prob_hit), a miss logit(prob_miss), each voxel is
  // held within [clamp_min, clamp_max] and is occupied from occupancy_threshold on.
  p.prob_hit = m.number_or("prob_hit", p.prob_hit, 0.501, 0.999);
  p.prob_miss = m.number_or("prob_miss", p.prob_miss, 0.001, 0.499);
  p.clamp_min = m.number_or("clamp_min", p.clamp_min, 0.001, 0.999);
  p.clamp_max = m.number_or("clamp_max", p.clamp_max, 0.001, 0.999);
  p.occupancy_threshold = m.number_or("occupancy_threshold", p.occupancy_threshold, 0.001, 0.999);
  if (!(p.clamp_min < p.occupancy_threshold)) m.fail("clamp_min", "a probability below occupancy_threshold");
  if (!(p.occupancy_threshold < p.clamp_max)) m.fail("clamp_max", "a probability above occupancy_threshold");
  return p;
}

}  // namespace

void read_sensing(const Section& top, Scenario& sc) {
  OnlineSettings& on = sc.mission.online;
  if (const std::optional<Section> l = top.optional_child("lidar")) {
    on.lidar = read_lidar(*l, on.lidar);
    l->finish();
  }
  on.lidar.seed = sc.seed;
  if (const std::optional<Section> a = top.optional_child("altimeter")) {
    on.altimeter_params = read_altimeter(*a, on.altimeter_params, on.altimeter);
    a->finish();
  }
  on.altimeter_params.seed = sc.seed ^ 0xa17u;  // its own noise stream, not the lidar's
  if (const std::optional<Section> m = top.optional_child("map")) {
    on.map = read_map(*m, on.map);
    m->finish();
  }
  on.apf.ground_clearance_m = on.map.ground_clearance_m;
}

}  // namespace geoflight::scenario::detail
