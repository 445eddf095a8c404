// The mission's reference, once a step: the trajectory evaluated at t, or the dynamic APF's
// reference held between its planner cycles.

#include <algorithm>
#include <chrono>

#include "mission.hpp"

namespace geoflight::sim::detail {

state::FlatReference Mission::reference(double t_s, const StepPhase& planner, const Eigen::Vector3d& p) {
  if (trajectory_) return trajectory_->evaluate(t_s);
  if (planner.first()) planner_cycle(t_s, p);
  return dynamic_->reference_at(planner.index() * dt_s_);
}

const planning::ApfForce& Mission::force_at(const Eigen::Vector3d& p, const Eigen::Vector3d& goal) {
  if (trajectory_) last_force_ = planning::total_force(p, goal, sc_.mission.offline.apf, known_);
  return last_force_;
}

// One planner cycle from the APF's own point q (the paper's p_d): apf_dynamic against the known
// obstacles; apf_online against the map, through the escape while it is on (an escape that
// gave up stops the planner as its own detector would).
void Mission::planner_cycle(double t_s, const Eigen::Vector3d& p) {
  using Clock = std::chrono::steady_clock;
  const double dt_plan = planner_every_ * dt_s_;
  const bool escaping = escape_ && sc_.mission.online.escape;
  const Eigen::Vector3d q = dynamic_->apf_point();
  const auto p0 = Clock::now();
  if (online_) online_->update(q, dt_plan);
  if (escaping) {
    escape_->update(q, dynamic_->goal(), dt_plan);
    if (escape_->core().state() == planning::EscapeState::kGaveUp &&
        dynamic_->state().status != planning::ApfStatus::stuck)
      dynamic_->set_stuck();
  }
  const planning::DesiredState& d = !online_ ? dynamic_->step(q, dt_plan, known_, 0.0, &p)
                                    : escaping ? dynamic_->step(q, dt_plan, *escape_, 0.0, &p)
                                               : dynamic_->step(q, dt_plan, *online_, 0.0, &p);
  if (online_) {
    apf_time_s_ += std::chrono::duration<double>(Clock::now() - p0).count();
    ++apf_cycles_;
  }
  last_force_ = d.force;
  max_repulsive = std::max(max_repulsive, d.force.repulsive.norm());
  if (d.status == planning::ApfStatus::stuck && !planner_stuck) {
    planner_stuck = true;
    stuck_at_s = t_s;
    stuck_where = d.p_d;
  }
}

}  // namespace geoflight::sim::detail
