// summary.json: one object, keys in the order of docs/log_format.md, optional ones null when
// they do not apply and any non-finite number null (nlohmann-json writes them so).

#include <cmath>
#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "geoflight/runner/runner.hpp"

namespace geoflight::sim {
namespace {

using Json = nlohmann::ordered_json;

/// A whole number is written as one (25, not 25.0: the file's numbers read as before), any
/// other double as the shortest text that reads back to it.
Json number(double v) {
  if (std::isfinite(v) && v == std::trunc(v) && std::fabs(v) < 9007199254740992.0 && !(v == 0.0 && std::signbit(v)))
    return static_cast<std::int64_t>(v);
  return v;
}
template <class T>
Json optional(const std::optional<T>& v) {
  if (!v) return nullptr;
  if constexpr (std::is_floating_point_v<T>) return number(*v);
  else return *v;
}

}  // namespace

std::string Summary::to_json() const {
  Json j;
  j["scenario"] = scenario;
  j["status"] = status;
  j["status_detail"] = status_detail;
  j["goals_reached"] = goals_reached;
  j["goals_total"] = goals_total;
  j["collisions"] = collisions;
  j["min_clearance_m"] = optional(min_clearance_m);
  j["final_position_error_m"] = number(final_position_error_m);
  j["rms_position_error_m"] = number(rms_position_error_m);
  j["max_position_error_m"] = number(max_position_error_m);
  j["steady_state_position_error_m"] = number(steady_state_position_error_m);
  j["max_attitude_error_rad"] = number(max_attitude_error_rad);
  j["max_thrust_N"] = number(max_thrust_N);
  j["saturated_fraction"] = number(saturated_fraction);
  j["sim_time_s"] = number(sim_time_s);
  j["duration_s"] = number(duration_s);
  j["mission_done_s"] = optional(mission_done_s);
  j["wall_time_s"] = number(wall_time_s);
  j["real_time_factor"] = number(real_time_factor);
  j["steps"] = steps;
  j["estimated_mass_kg"] = optional(estimated_mass_kg);
  j["true_mass_kg"] = number(true_mass_kg);
  j["max_repulsive_force"] = optional(max_repulsive_force);
  j["path_length_m"] = optional(path_length_m);
  j["time_to_goal_s"] = optional(time_to_goal_s);
  j["max_desired_acceleration_mps2"] = optional(max_desired_acceleration_mps2);
  j["max_desired_jerk_mps3"] = number(max_desired_jerk_mps3);
  j["thrust_saturated_fraction"] = number(thrust_saturated_fraction);
  j["torque_saturated_fraction"] = number(torque_saturated_fraction);
  j["ground_touches"] = ground_touches;
  j["actuators"] = actuators;
  j["onboard_precision"] = onboard_precision;
  j["retimed_duration_factor"] = optional(retimed_duration_factor);
  j["reference_guard_cycles"] = optional(reference_guard_cycles);
  j["occupied_voxels"] = optional(occupied_voxels);
  j["local_minima_escaped"] = optional(local_minima_escaped);
  j["lidar_scan_us"] = optional(lidar_scan_us);
  j["map_update_us"] = optional(map_update_us);
  j["apf_query_us"] = optional(apf_query_us);
  j["world_seed"] = optional(world_seed);
  j["control_step_us"] = number(control_step_us);
  // Invalid UTF-8 in a name is replaced rather than thrown on: writing the summary never fails.
  return j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace geoflight::sim
