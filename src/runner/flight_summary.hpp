#pragma once
// The summary of a flight (summary.json without the wall-time keys, which the runner adds):
// the statistics read out, the status and the sentence that says why.

#include <string>

#include "flight_monitor.hpp"
#include "flight_statistics.hpp"
#include "mission.hpp"
#include "onboard_estimation.hpp"
#include "geoflight/runner/runner.hpp"

namespace geoflight::sim::detail {

/// How the flight ended.
struct FlightEnd {
  ExitStatus status = ExitStatus::kTimeout;
  long long steps = 0;          ///< plant steps taken
  double sim_time_s = 0.0;
  double duration_s = 0.0;  ///< asked
  Eigen::Vector3d final_position_m = Eigen::Vector3d::Zero();
};

/// Every key of summary.json but wall_time_s and real_time_factor. `estimation` is null
/// without the estimator; `envelope`: the mission's flight envelope is on.
Summary summarize(const scenario::Scenario& sc, const FlightEnd& end, const FlightStatistics& stats,
                  const FlightMonitor& monitor, const Mission& mission, const EstimatorReadout* estimation,
                  bool envelope);

/// summary.json's status_detail: why the flight ended so, then the rotor limits, ground touches
/// and injected faults.
std::string status_detail(const scenario::Scenario& sc, const Summary& s, const FlightMonitor& monitor,
                          const Mission& mission);

}  // namespace geoflight::sim::detail
