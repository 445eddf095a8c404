// Scenarios, flights and their results. A flight runs in C++ with the GIL released; the
// progress callback takes the GIL back every 1 % of the steps, to report progress and to let
// Ctrl-C (or any Python exception) abandon the flight.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <charconv>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "bindings.hpp"
#include "geoflight/runner/runner.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/scenario/world_generator.hpp"

namespace geoflight::python {
namespace py = pybind11;
using scenario::MissionKind;
using scenario::Scenario;
using scenario::ScenarioError;

namespace {

MissionKind kind_of(const std::string& s) {
  for (MissionKind k : {MissionKind::kWaypoints, MissionKind::kApfOffline, MissionKind::kApfDynamic, MissionKind::kApfOnline})
    if (s == scenario::name_of(k)) return k;
  throw py::value_error("mission.type: expected one of waypoints, apf_offline, apf_dynamic, apf_online, got '" + s + "'");
}

/// A dict of overrides as uav_sim's --set strings: "key.path=value", the value as YAML. JSON is
/// YAML, so numbers, booleans, lists and mappings go through json.dumps; a str is passed as
/// written on a command line.
std::vector<std::string> override_specs(const py::object& overrides) {
  std::vector<std::string> specs;
  if (overrides.is_none()) return specs;
  if (!py::isinstance<py::dict>(overrides)) throw py::type_error("overrides: expected a dict {key.path: value}");
  const py::object dumps = py::module_::import("json").attr("dumps");
  for (const auto& kv : overrides.cast<py::dict>()) {
    const std::string key = py::str(kv.first);
    const py::handle v = kv.second;
    std::string value;
    if (py::isinstance<py::str>(v)) value = v.cast<std::string>();
    else if (py::hasattr(v, "tolist")) value = dumps(v.attr("tolist")()).cast<std::string>();  // NumPy
    else value = dumps(v).cast<std::string>();
    specs.push_back(key + "=" + value);
  }
  return specs;
}

/// uav_sim's message for a file it could not read: every error of the loader is reported as
/// a ScenarioError with the text uav_sim prints after "uav_sim: ".
template <class F>
Scenario loaded(F&& load) {
  try {
    py::gil_scoped_release nogil;
    return load();
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::exception& e) {
    throw ScenarioError(e.what());
  }
}

/// One flight's results: the summary, the log (as uav_sim writes it, and as numbers), and the
/// online missions' map voxels and lidar returns.
class Flight {
 public:
  explicit Flight(sim::RunResult r) : r_(std::move(r)) {}

  py::dict summary() const {
    return py::module_::import("json").attr("loads")(r_.summary.to_json()).cast<py::dict>();
  }
  const sim::RunResult& result() const { return r_; }
  std::string log_csv() const { return std::string(r_.log.text()); }
  const std::vector<std::string>& columns() const { return r_.log.columns(); }

  /// The log's numbers parsed from its text, so that they are exactly the numbers of log.csv.
  py::array_t<double> log_array() {
    std::call_once(parsed_, [this] { parse(); });
    py::array_t<double> a({static_cast<py::ssize_t>(r_.log.rows()), static_cast<py::ssize_t>(columns().size())});
    std::copy(values_.begin(), values_.end(), a.mutable_data());
    return a;
  }

  py::dict log() {
    const py::array_t<double> a = log_array();
    py::dict d;
    const py::object take = a.attr("__getitem__");
    for (std::size_t c = 0; c < columns().size(); ++c)
      d[py::str(columns()[c])] = take(py::make_tuple(py::slice(py::none(), py::none(), py::none()), c));
    return d;
  }

  static py::array_t<double> points(const std::vector<Eigen::Vector3d>& pts) {
    py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), py::ssize_t{3}});
    double* out = a.mutable_data();
    for (const auto& p : pts) out = std::copy(p.data(), p.data() + 3, out);
    return a;
  }

 private:
  void parse() {
    const std::string_view text = r_.log.text();
    std::size_t pos = text.find('\n') + 1;  // past the header
    values_.reserve(r_.log.rows() * columns().size());
    while (pos < text.size()) {
      const char* p = text.data() + pos;
      const char* end = text.data() + text.size();
      double v = 0.0;
      auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc()) {  // nan, inf and -inf are spelled so; from_chars reads them too
        throw std::runtime_error("log.csv: cannot read '" + std::string(p, std::min<std::size_t>(12, end - p)) + "'");
      }
      values_.push_back(v);
      pos = static_cast<std::size_t>(next - text.data()) + 1;  // past ',' or '\n'
    }
  }

  sim::RunResult r_;
  std::once_flag parsed_;
  std::vector<double> values_;
};

/// The progress callback: Python's exceptions (KeyboardInterrupt from Ctrl-C among them) stop
/// the flight; `report` is None, True (a bar on sys.stderr) or a callable taking the fraction.
std::function<void(double)> progress_callback(py::object report) {
  auto bar_shown = std::make_shared<bool>(false);
  auto start = std::chrono::steady_clock::now();
  auto shared = std::make_shared<py::object>(std::move(report));
  return [shared, bar_shown, start](double f) {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    const py::object& r = *shared;
    if (r.is_none() || (py::isinstance<py::bool_>(r) && !r.cast<bool>())) return;
    if (py::isinstance<py::bool_>(r)) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (el < 1.0 && !*bar_shown) return;
      *bar_shown = true;
      const py::object err = py::module_::import("sys").attr("stderr");
      err.attr("write")(sim::progress_bar(f, el));
      err.attr("flush")();
      return;
    }
    r(f);
  };
}

std::unique_ptr<Flight> fly(const Scenario& sc, std::optional<double> duration_s, py::object progress, bool log_thread) {
  sim::RunOptions opts;
  opts.duration_s = duration_s.value_or(-1.0);
  opts.progress = progress_callback(std::move(progress));
  opts.log_thread = log_thread;
  try {
    py::gil_scoped_release nogil;
    return std::make_unique<Flight>(sim::run(sc, opts));
  } catch (const py::error_already_set&) {
    throw;
  } catch (const ScenarioError&) {
    throw;
  } catch (const std::exception& e) {  // set-up errors (meshes, planner parameters), as uav_sim prints them
    throw ScenarioError(sc.source_file + ": " + e.what());
  }
}

}  // namespace

void bind_world(py::module_& m) {
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError)
      .attr("__doc__") = "A bad scenario file, override or set-up: the message is what uav_sim prints after "
                         "'uav_sim: ' (file, line, column, key and what was expected). A ValueError.";

  using scenario::EstimatorSettings;
  using scenario::Mission;
  using scenario::TimedWaypoint;

  py::class_<TimedWaypoint> wp(m, "TimedWaypoint",
                              "A waypoint of a waypoints mission: time (s), position (m, NED), yaw (rad).");
  wp.def(py::init([](double t_s, const Eigen::Vector3d& p, double yaw) { return TimedWaypoint{t_s, p, yaw}; }),
         py::arg("t_s"), py::arg("position_m"), py::arg("yaw_rad") = 0.0)
      .def_readwrite("t_s", &TimedWaypoint::t_s)
      .def_readwrite("yaw_rad", &TimedWaypoint::yaw_rad);
  def_eigen(wp, "position_m", &TimedWaypoint::position_m, "m, NED");

  // The sections a planner study tunes: the lidar, the map, the online repulsion, the APF
  // planners' parameters and the reference limits. Field names are the C++ ones.
  using sensors::LidarParams;
  py::class_<LidarParams> lp(m, "LidarParams", "A ray-cast lidar (the paper's Table VII by default).");
  lp.def_readwrite("rate_hz", &LidarParams::rate_hz, "scan rate, Hz")
      .def_readwrite("beams_per_layer", &LidarParams::beams_per_layer)
      .def_readwrite("azimuth_min_rad", &LidarParams::azimuth_min_rad)
      .def_readwrite("azimuth_max_rad", &LidarParams::azimuth_max_rad)
      .def_readwrite("layer_elevations_rad", &LidarParams::layer_elevations_rad, "a list, copied")
      .def_readwrite("range_min_m", &LidarParams::range_min_m, "closer returns are dropped")
      .def_readwrite("range_max_m", &LidarParams::range_max_m, "farther returns are dropped")
      .def_readwrite("resolution_m", &LidarParams::resolution_m, "range rounding; 0 disables")
      .def_readwrite("noise_sigma_m", &LidarParams::noise_sigma_m, "Gaussian range noise; 0 disables")
      .def_readwrite("seed", &LidarParams::seed);
  copyable(lp);

  using mapping::OccupancyMapParams;
  py::class_<OccupancyMapParams> mp(m, "OccupancyMapParams", "The OctoMap built in flight from the lidar.");
  mp.def_readwrite("resolution_m", &OccupancyMapParams::resolution_m, "voxel edge, m")
      .def_readwrite("insert_max_range_m", &OccupancyMapParams::insert_max_range_m)
      .def_readwrite("clear_range_m", &OccupancyMapParams::clear_range_m, "free space is cleared this far")
      .def_readwrite("clear_every_n_scans", &OccupancyMapParams::clear_every_n_scans, "0 never clears")
      .def_readwrite("clear_stop_short_m", &OccupancyMapParams::clear_stop_short_m)
      .def_readwrite("clear_along_no_returns", &OccupancyMapParams::clear_along_no_returns)
      .def_readwrite("reject_ground", &OccupancyMapParams::reject_ground)
      .def_readwrite("ground_clearance_m", &OccupancyMapParams::ground_clearance_m)
      .def_readwrite("prob_hit", &OccupancyMapParams::prob_hit)
      .def_readwrite("prob_miss", &OccupancyMapParams::prob_miss)
      .def_readwrite("clamp_min", &OccupancyMapParams::clamp_min)
      .def_readwrite("clamp_max", &OccupancyMapParams::clamp_max)
      .def_readwrite("occupancy_threshold", &OccupancyMapParams::occupancy_threshold);
  copyable(mp);

  using mapping::OnlineApfParams;
  py::class_<OnlineApfParams> oa(m, "OnlineApfParams", "The repulsion of section VII-B from the map's voxels.");
  oa.def_readwrite("repulsive", &OnlineApfParams::repulsive, "k_r, eta_0, gamma for every voxel")
      .def_readwrite("vehicle_radius_m", &OnlineApfParams::vehicle_radius_m)
      .def_property(
          "mode", [](const OnlineApfParams& a) { return std::string(mapping::to_string(a.mode)); },
          [](OnlineApfParams& a, const std::string& s) {
            for (auto k : {mapping::OnlineRepulsionMode::kPointSum, mapping::OnlineRepulsionMode::kAreaWeighted,
                           mapping::OnlineRepulsionMode::kNormalisedSum, mapping::OnlineRepulsionMode::kNearest})
              if (s == mapping::to_string(k)) return void(a.mode = k);
            throw py::value_error("mode: unknown repulsion mode '" + s + "'");
          },
          "how the voxels' forces are combined (the names of the scenario key apf.mode)")
      .def_readwrite("eta_min_m", &OnlineApfParams::eta_min_m)
      .def_readwrite("smoothing_time_constant_s", &OnlineApfParams::smoothing_time_constant_s, "0: off")
      .def_readwrite("max_rate_per_s", &OnlineApfParams::max_rate_per_s)
      .def_readwrite("max_force", &OnlineApfParams::max_force);
  copyable(oa);

  using scenario::OnlineSettings;
  py::class_<OnlineSettings> on(m, "OnlineSettings", "apf_online missions: the sensors, the map and the repulsion.");
  on.def_readwrite("lidar", &OnlineSettings::lidar)
      .def_readwrite("altimeter", &OnlineSettings::altimeter, "the downward altimeter's returns enter the map")
      .def_readwrite("altimeter_params", &OnlineSettings::altimeter_params)
      .def_readwrite("map", &OnlineSettings::map)
      .def_readwrite("apf", &OnlineSettings::apf)
      .def_readwrite("escape", &OnlineSettings::escape, "the local-minimum escape (beyond the paper)");
  copyable(on);

  using planning::DynamicApfParams;
  py::class_<DynamicApfParams> dp(m, "DynamicApfParams", "apf_dynamic and apf_online: the APF stepped in the loop.");
  dp.def_readwrite("apf", &DynamicApfParams::apf, "the APF laws' parameters (eqs. 14-22)")
      .def_readwrite("goal_tolerance_m", &DynamicApfParams::goal_tolerance_m)
      .def_readwrite("max_speed_mps", &DynamicApfParams::max_speed_mps)
      .def_readwrite("max_time_s", &DynamicApfParams::max_time_s);
  copyable(dp);

  using planning::OfflinePlannerParams;
  py::class_<OfflinePlannerParams> op(m, "OfflinePlannerParams", "apf_offline: the APF path planned before the flight.");
  op.def_readwrite("apf", &OfflinePlannerParams::apf, "the APF laws' parameters (eqs. 14-22)")
      .def_readwrite("goal_tolerance_m", &OfflinePlannerParams::goal_tolerance_m)
      .def_readwrite("max_iterations", &OfflinePlannerParams::max_iterations)
      .def_readwrite("max_time_s", &OfflinePlannerParams::max_time_s)
      .def_readwrite("escape", &OfflinePlannerParams::escape);
  copyable(op);

  using model::FlightEnvelopeParams;
  py::class_<FlightEnvelopeParams> fe(m, "FlightEnvelopeParams", "What the references may ask of the vehicle.");
  fe.def_readwrite("thrust_fraction", &FlightEnvelopeParams::thrust_fraction)
      .def_readwrite("torque_fraction", &FlightEnvelopeParams::torque_fraction)
      .def_readwrite("max_tilt_rad", &FlightEnvelopeParams::max_tilt_rad)
      .def_readwrite("max_acceleration_mps2", &FlightEnvelopeParams::max_acceleration_mps2, "0: derived")
      .def_readwrite("max_jerk_mps3", &FlightEnvelopeParams::max_jerk_mps3, "0: derived")
      .def_readwrite("max_snap_mps4", &FlightEnvelopeParams::max_snap_mps4, "0: derived");
  copyable(fe);

  py::class_<Mission>(m, "Mission", "The scenario's mission section (see docs/scenario_reference.md).")
      .def_property(
          "type", [](const Mission& x) { return std::string(scenario::name_of(x.kind)); },
          [](Mission& x, const std::string& s) { x.kind = kind_of(s); },
          "waypoints, apf_offline, apf_dynamic or apf_online")
      .def_readwrite("waypoints", &Mission::waypoints, "waypoints missions (a list, copied)")
      .def_readwrite("goals", &Mission::goals, "APF missions: the goals in order, m (a list, copied)")
      .def_readwrite("goal_tolerance_m", &Mission::goal_tolerance_m)
      .def_readwrite("stop_when_done", &Mission::stop_when_done)
      .def_readwrite("settle_s", &Mission::settle_s)
      .def_readwrite("yaw_rad", &Mission::yaw_rad)
      .def_readwrite("planner_rate_hz", &Mission::planner_rate_hz)
      .def_readwrite("waypoint_spacing_s", &Mission::waypoint_spacing_s)
      .def_readwrite("limits_enabled", &Mission::limits_enabled)
      .def_readwrite("limits", &Mission::limits, "mission.limits")
      .def_readwrite("offline", &Mission::offline, "apf_offline's planner")
      .def_readwrite("dynamic", &Mission::dynamic, "apf_dynamic's and apf_online's planner")
      .def_readwrite("online", &Mission::online, "apf_online's lidar, map and repulsion")
      .def_readwrite("all_points", &Mission::all_points)
      .def_readwrite("all_points_spacing_m", &Mission::all_points_spacing_m);

  py::class_<EstimatorSettings>(m, "EstimatorSettings", "The scenario's estimator section (eqs. 23-27).")
      .def_readwrite("enabled", &EstimatorSettings::enabled)
      .def_readwrite("order", &EstimatorSettings::order, "r of eqs. (23)-(25)")
      .def_readwrite("cutoff_radps", &EstimatorSettings::cutoff_radps, "Butterworth cutoff, rad/s")
      .def_readwrite("compensate", &EstimatorSettings::compensate)
      .def_readwrite("adapt_mass", &EstimatorSettings::adapt_mass);

  py::class_<Flight>(m, "FlightResult", "One flight's results, as uav_sim writes them.")
      .def_property_readonly("summary", &Flight::summary, "summary.json as a dict")
      .def_property_readonly("log_columns", &Flight::columns, "log.csv's column names (SI units in the names)")
      .def_property_readonly("log_array", &Flight::log_array, "log.csv's numbers, one row per sample (a copy)")
      .def_property_readonly("log", &Flight::log, "log.csv as {column: 1-D array}")
      .def_property_readonly("log_csv", &Flight::log_csv, "log.csv's text, byte for byte")
      .def_property_readonly("map_voxels", [](const Flight& f) { return Flight::points(f.result().map_voxels); },
                             "online missions: the occupied voxel centres at the end, (N, 3), m, NED")
      .def_property_readonly("lidar_hits", [](const Flight& f) { return Flight::points(f.result().lidar_hits); },
                             "online missions: a sample of the lidar returns, (N, 3), m, NED")
      .def(
          "write",
          [](const Flight& f, const std::string& out_dir) {
            py::gil_scoped_release nogil;
            sim::write_outputs(f.result(), out_dir);
          },
          py::arg("out_dir"), "writes log.csv, summary.json (and the map files) into out_dir, as uav_sim does");

  py::class_<Scenario>(m, "Scenario",
                       "A mission as read from a scenario file. Its values can be read and changed as "
                       "attributes; parameter checks run when the flight is set up.")
      .def_readwrite("name", &Scenario::name)
      .def_readonly("source_file", &Scenario::source_file)
      .def_readwrite("vehicle", &Scenario::vehicle, "the vehicle the controller is told about")
      .def_readwrite("plant", &Scenario::plant, "the vehicle the simulator flies")
      .def_readwrite("ideal_actuators", &Scenario::ideal_actuators)
      .def_readwrite("controller", &Scenario::controller)
      .def_property(
          "onboard_precision",
          [](const Scenario& s) { return s.onboard_precision == Scenario::Precision::kFloat ? "float" : "double"; },
          [](Scenario& s, const std::string& p) {
            if (p != "double" && p != "float") throw py::value_error("onboard_precision: expected double or float");
            s.onboard_precision = p == "float" ? Scenario::Precision::kFloat : Scenario::Precision::kDouble;
          })
      .def_readwrite("simulator", &Scenario::sim, "the RK4 step and the ground")
      .def_readwrite("duration_s", &Scenario::duration_s)
      .def_readwrite("start", &Scenario::start, "the initial state")
      .def_readwrite("mission", &Scenario::mission)
      .def_readwrite("estimator", &Scenario::estimator)
      .def_readwrite("vehicle_radius_m", &Scenario::vehicle_radius_m, "collision sphere")
      .def_readwrite("log_rate_hz", &Scenario::log_rate_hz)
      .def_readwrite("seed", &Scenario::seed)
      .def_readonly("world_seed", &Scenario::world_seed,
                    "generate.seed when the file's generate: section drew the world, else None")
      .def_readonly("resolved_yaml", &Scenario::resolved_yaml,
                    "the scenario file that flies this scenario again, as loaded: overrides applied, a "
                    "generate: section replaced by what it drew (uav_sim --write-scenario); attribute "
                    "changes made since loading are not in it")
      .def_property_readonly("obstacle_names",
                             [](const Scenario& s) {
                               std::vector<std::string> n;
                               for (const auto& o : s.obstacles) n.push_back(o.name);
                               return n;
                             })
      .def("__copy__", [](const Scenario& s) { return Scenario(s); })
      .def("__deepcopy__", [](const Scenario& s, py::dict) { return Scenario(s); }, py::arg("memo"))
      .def("run", &fly, py::arg("duration_s") = py::none(), py::arg("progress") = py::none(),
           py::arg("log_thread") = true, "flies the scenario (see geoflight.run)")
      .def("__repr__", [](const Scenario& s) {
        return "Scenario('" + s.name + "', " + scenario::name_of(s.mission.kind) + ", " + std::to_string(s.duration_s) + " s)";
      });

  m.def(
      "load_scenario",
      [](const std::string& path, py::object overrides) {
        const std::vector<std::string> specs = override_specs(overrides);
        return loaded([&] { return scenario::load_scenario(scenario::resolve_scenario_path(path), specs); });
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Reads a scenario file (or a bare name from the data directory) with overrides "
      "{key.path: value}, the keys and checks of uav_sim --set. Raises ScenarioError naming the "
      "file, line, column and key.");
  m.def(
      "parse_scenario",
      [](const std::string& text, const std::string& label, py::object overrides) {
        const std::vector<std::string> specs = override_specs(overrides);
        return loaded([&] { return scenario::parse_scenario(text, label, specs); });
      },
      py::arg("text"), py::arg("label") = "<string>", py::arg("overrides") = py::none(),
      "Reads scenario text; `label` stands for the file name in messages.");
  m.def("run", &fly, py::arg("scenario"), py::arg("duration_s") = py::none(), py::arg("progress") = py::none(),
        py::arg("log_thread") = true,
        "Flies a scenario and returns its FlightResult. The GIL is released while it flies (threads "
        "run flights in parallel). progress: None, True (a bar on sys.stderr) or a callable taking "
        "the fraction done. Ctrl-C abandons the flight with KeyboardInterrupt. log_thread: format "
        "log.csv on a second thread (the same text); pass False when other flights keep every core "
        "busy, where the extra thread only competes with them.");
  m.def("data_directory", &scenario::data_directory, "where bare scenario names are looked up");
  m.def("accepted_keys", &scenario::accepted_keys, "every scenario key path read so far in this process");
}

}  // namespace geoflight::python
