#pragma once
// log.csv: one table of column name and value (flight_log.cpp), so that the header and the
// row are written from the same list and cannot drift apart. The estimator's columns appear
// with the estimator, the APF's on APF missions, the wind's and the aerodynamic force's with
// a wind field or aerodynamics (so that a scenario without them logs what it always did).
// docs/log_format.md describes every column.
//
// The loop copies each row's sources into a ring of records; a second thread turns them into
// text, so that the loop does not wait for the number formatting (about 600 ns a row of 39
// numbers, two thirds of free_flight's logging). The text is the same, row for row, as the
// loop formatting them itself would give, which it does on a one-core machine or when
// RunOptions::log_thread is off.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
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

/// What one row of the log is read from: copies, so that the row can be formatted after the
/// loop has moved on. The parts a scenario does not log are left as they are.
struct LogSample {
  double t_s = 0.0;                  ///< the time of the state x (after the step)
  state::RigidBodyState x;           ///< the true state
  Eigen::Quaterniond q;              ///< x.R as a quaternion (set by the formatter)
  state::FlatReference ref;
  control::ControllerOutput out;
  EstimatorReadout estimator;        ///< with the estimator's columns
  planning::ApfForce force;          ///< with the APF's columns
  double clearance_m = 0.0;          ///< -1 without obstacles
  QuadrotorSim::AeroReadout aero;    ///< with wind or aerodynamics
};

class FlightLog {
 public:
  /// Writes the header into `csv`, which must outlive the log, and reserves room for `rows`
  /// rows. With `thread` (and a second core) the rows are formatted on a thread of their own.
  FlightLog(io::CsvLog& csv, bool estimator, bool apf, bool aero, std::size_t rows, bool thread);
  ~FlightLog();
  FlightLog(const FlightLog&) = delete;
  FlightLog& operator=(const FlightLog&) = delete;

  /// The record of the next row, to be filled and then handed over by commit(). With the
  /// thread, commit() may wait for a free record (only when rows come faster than the thread
  /// formats them: a log at every step).
  LogSample& next();
  void commit();
  /// Every committed row in the CsvLog; rethrows what formatting threw (out of memory).
  void finish();

 private:
  using Value = double (*)(const LogSample&);
  /// Records (225 KiB): 2.5 s of a 100 Hz log, 0.75 ms of free_flight's wall time, more than the
  /// thread takes to start and map the text's pages (0.3 ms), so that the loop need not wait for it.
  static constexpr std::size_t kRing = 256;
  static constexpr std::size_t kPublishEvery = 16;  ///< records; a divisor of kRing

  void format(LogSample& s);
  void work(std::size_t rows) noexcept;
  void publish() noexcept;
  void stop() noexcept;

  io::CsvLog& csv_;
  std::vector<Value> values_;  ///< the selected columns' values, in column order
  std::vector<double> row_;    ///< one row's numbers, on the formatting side
  LogSample staging_;  ///< the record the loop fills; with the thread, then streamed to the ring
  std::unique_ptr<LogSample[]> ring_;  ///< kRing records, with the thread
  // Rows committed by the loop and formatted by the thread; the ring holds those in between.
  // Each side writes its own cache line: a line both write moves between the cores at every
  // write (and the rest of the loop's state must not share one with them either).
  alignas(64) std::size_t committed_ = 0;
  std::size_t formatted_seen_ = 0;  ///< formatted_ when the loop last read it
  alignas(64) std::atomic<std::size_t> published_{0};
  alignas(64) std::atomic<std::size_t> formatted_{0};
  std::atomic<bool> done_{false};
  alignas(64) char end_of_shared_lines_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace geoflight::sim::detail
