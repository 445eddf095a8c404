#pragma once
// Fault injection (the scenario's `faults:` section): noise and bias on the state the
// controller and the estimator are fed, rotor faults switched on by time, and dropped or
// spurious lidar beams. The plant itself is never corrupted. Each fault draws from its own
// generator seeded by the scenario's seed, so a run is reproducible.

#include <cstdint>
#include <random>
#include <vector>

#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/sensors/lidar.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/rigid_body_state.hpp"

namespace geoflight::sim::detail {

/// Gaussian noise and constant bias on the measured state (faults.state_noise).
class StateNoiseInjector {
 public:
  StateNoiseInjector(const scenario::StateNoise& noise, std::uint64_t seed);

  bool active() const noexcept { return active_; }
  /// What the sensors tell the controller: `truth` itself when no noise is configured.
  const state::RigidBodyState& measure(const state::RigidBodyState& truth);
  /// The estimator's inputs v, omega and R from `truth`, corrupted the same way.
  void estimator_input(const state::RigidBodyState& truth, estimation::WrenchEstimatorInput& in);

 private:
  Eigen::Vector3d randn3(double sigma);

  scenario::StateNoise noise_;
  bool active_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  state::RigidBodyState measured_;
};

/// Rotor faults (faults.rotors): each rotor's effectiveness from its fault's start time on.
class RotorFaultSchedule {
 public:
  explicit RotorFaultSchedule(std::vector<scenario::RotorFault> faults);

  /// Applies to `plant` every fault that has started by time t.
  void apply(double t_s, QuadrotorSim& plant) {
    while (applied_ < faults_.size() && faults_[applied_].start_s <= t_s) apply_next(plant);
  }

 private:
  void apply_next(QuadrotorSim& plant);

  std::vector<scenario::RotorFault> faults_;  ///< by start time
  std::size_t applied_ = 0;
  model::RotorVector effectiveness_ = model::RotorVector::Ones();
};

/// Lidar faults (faults.lidar): dropped beams become no-returns, spurious ones return at a
/// random range within the lidar's.
class LidarFaultInjector {
 public:
  LidarFaultInjector(const scenario::LidarFaults& faults, const sensors::LidarParams& lidar, std::uint64_t seed);

  bool active() const noexcept { return faults_.dropout_fraction > 0.0 || faults_.spurious_fraction > 0.0; }
  /// Corrupts `scan` in place (nothing when no lidar fault is configured).
  void corrupt(sensors::Scan& scan);

 private:
  scenario::LidarFaults faults_;
  double range_min_m_, range_max_m_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
};

/// Every fault of a scenario.
struct FaultInjection {
  explicit FaultInjection(const scenario::Scenario& sc)
      : state_noise(sc.faults.state_noise, sc.seed),
        rotors(sc.faults.rotors),
        lidar(sc.faults.lidar, sc.mission.online.lidar, sc.seed ^ 0x9e3779b97f4a7c15ULL) {}

  StateNoiseInjector state_noise;
  RotorFaultSchedule rotors;
  LidarFaultInjector lidar;
};

}  // namespace geoflight::sim::detail
