#pragma once
// The mission: set up before the loop from the scenario (everything here that allocates runs
// in the constructor), then asked for the reference once a step.
//   waypoints    a minimum-jerk trajectory through the timed waypoints
//   apf_offline  the paper's chart, goal after goal, then a minimum-jerk trajectory through its
//                waypoints (re-timed into the flight envelope)
//   apf_dynamic  the dynamic APF, stepped at the planner rate against the known obstacles
//   apf_online   the dynamic APF against the map the lidar builds (OnlineSensing), with the
//                local-minimum escape around it

#include <memory>
#include <optional>

#include "loop_rates.hpp"
#include "online_sensing.hpp"
#include "geoflight/mapping/online_apf.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/scenario/scenario.hpp"
#include "geoflight/trajectory/feasible_timing.hpp"
#include "geoflight/trajectory/min_jerk.hpp"
#include "geoflight/world/obstacle_world.hpp"
#include "geoflight/world/surface_points.hpp"

namespace geoflight::sim::detail {

/// The dynamic APF's parameters for a scenario: its v_d shaped within the flight envelope and,
/// while the local-minimum escape is on (apf_online), the planner's own stuck window disabled.
planning::DynamicApfParams dynamic_apf_params(const scenario::Scenario& sc,
                                              const std::optional<model::FlightEnvelope>& envelope);

class Mission {
 public:
  /// Plans the mission (the offline chart runs here) and builds its planners and sensors.
  /// `world` must outlive the mission. Throws what the planners' parameters throw.
  Mission(const scenario::Scenario& sc, const world::ObstacleWorld& world,
          const std::optional<model::FlightEnvelope>& envelope, double dt_s);

  /// The reference of time t. On the planner's cycles (`planner.first()`) the dynamic APF
  /// steps from its own point, with the measured position `p` for its guards.
  state::FlatReference reference(double t_s, const StepPhase& planner, const Eigen::Vector3d& p);
  /// The next goal of the dynamic planners (the trajectories hold all goals already).
  void set_goal(const Eigen::Vector3d& goal) {
    if (dynamic_) dynamic_->set_goal(goal);
  }
  /// The APF's force for the log: the dynamic planner's last one, or for a trajectory the
  /// offline field at p towards `goal` (for the plots).
  const planning::ApfForce& force_at(const Eigen::Vector3d& p, const Eigen::Vector3d& goal);

  /// apf_online: the sensors and the map (null otherwise).
  OnlineSensing* sensing() noexcept { return sensing_.get(); }
  const OnlineSensing* sensing() const noexcept { return sensing_.get(); }
  const planning::DynamicApf* dynamic() const noexcept { return dynamic_.get(); }
  const planning::LocalMinimumEscape<mapping::OnlineApfSource>* escape() const noexcept { return escape_.get(); }
  int planner_every() const noexcept { return planner_every_; }

  // What the planners report, for the summary.
  double max_repulsive = 0.0;
  double path_length = 0.0;
  bool planner_stuck = false;
  double stuck_at_s = -1.0;  ///< dynamic planners: when they first stalled
  Eigen::Vector3d stuck_where = Eigen::Vector3d::Zero();     ///< ... and the p_d they held
  int chart_minima_escaped = 0;                              ///< apf_offline with the escape: over all legs
  Eigen::Vector3d chart_stuck_at = Eigen::Vector3d::Zero();  ///< apf_offline: where a stuck leg ended
  trajectory::TimingReport timing;                           ///< apf_offline: the re-timing into the envelope
  /// apf_online: mean wall time of one planner cycle (map query, escape, dynamic-APF step), µs.
  double apf_query_us() const noexcept { return apf_cycles_ ? 1e6 * apf_time_s_ / apf_cycles_ : 0.0; }

 private:
  /// The offline and dynamic planners' view of the known obstacles: the nearest point of each
  /// (WorldApfSource) or all their surface points (the paper's "all points" mode).
  struct KnownObstacles {
    const world::WorldApfSource* nearest = nullptr;
    const world::AllPointsApfSource* all_points = nullptr;
    void operator()(const Eigen::Vector3d& q, planning::RepulsionAccumulator& acc) const noexcept {
      if (all_points) (*all_points)(q, acc);
      else (*nearest)(q, acc);
    }
  };

  void plan_waypoints();
  void plan_chart(const std::optional<model::FlightEnvelope>& envelope);
  void build_online(const world::ObstacleWorld& world);
  void planner_cycle(double t_s, const Eigen::Vector3d& p);

  const scenario::Scenario& sc_;
  double dt_s_;
  int planner_every_;
  std::unique_ptr<trajectory::MinJerkTrajectory> trajectory_;
  std::unique_ptr<planning::DynamicApf> dynamic_;
  std::unique_ptr<world::WorldApfSource> source_;
  std::unique_ptr<world::AllPointsApfSource> all_points_;
  KnownObstacles known_;
  std::unique_ptr<OnlineSensing> sensing_;
  std::unique_ptr<mapping::OnlineApfSource> online_;
  std::unique_ptr<planning::LocalMinimumEscape<mapping::OnlineApfSource>> escape_;
  planning::ApfForce last_force_{};
  double apf_time_s_ = 0.0;
  long long apf_cycles_ = 0;
};

}  // namespace geoflight::sim::detail
