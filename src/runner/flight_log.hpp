#pragma once
// log.csv: one table of column name and value (flight_log.cpp), so that the header and the
// row are written from the same list and cannot drift apart. The estimator's columns appear
// with the estimator, the APF's on APF missions, the wind's and the aerodynamic force's with
// a wind field or aerodynamics (so that a scenario without them logs what it always did). docs/log_format.md describes every column.

#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

#include "geoflight/control/geometric_controller.hpp"
#include "onboard_estimation.hpp"
#include "geoflight/io/csv_log.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/flat_reference.hpp"

namespace geoflight::sim::detail {

/// What one row of the log is read from.
struct LogSample {
  double t_s = 0.0;                         ///< the time of the state x (after the step)
  const state::RigidBodyState* x = nullptr;        ///< the true state
  Eigen::Quaterniond q;                     ///< x->R as a quaternion
  const state::FlatReference* ref = nullptr;
  const control::ControllerOutput* out = nullptr;
  const EstimatorReadout* estimator = nullptr;  ///< with the estimator's columns
  const planning::ApfForce* force = nullptr;            ///< with the APF's columns
  double clearance_m = 0.0;                 ///< -1 without obstacles
  const QuadrotorSim::AeroReadout* aero = nullptr;  ///< with wind or aerodynamics
};

class FlightLog {
 public:
  /// Writes the header into `csv` and reserves room for `rows` rows.
  FlightLog(io::CsvLog& csv, bool estimator, bool apf, bool aero, std::size_t rows);

  /// Appends one row.
  void write(const LogSample& s) {
    for (std::size_t i = 0; i < values_.size(); ++i) row_[i] = values_[i](s);
    csv_.row(row_.data(), row_.size());
  }

 private:
  using Value = double (*)(const LogSample&);

  io::CsvLog& csv_;
  std::vector<Value> values_;  ///< the selected columns' values, in column order
  std::vector<double> row_;
};

}  // namespace geoflight::sim::detail
