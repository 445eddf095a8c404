#include "fault_injection.hpp"

#include <algorithm>
#include <cmath>

#include "geoflight/math/so3.hpp"

namespace geoflight::sim::detail {

StateNoiseInjector::StateNoiseInjector(const scenario::StateNoise& noise, std::uint64_t seed)
    : noise_(noise), active_(noise.any()), rng_(seed) {}

const state::RigidBodyState& StateNoiseInjector::measure(const state::RigidBodyState& truth) {
  if (!active_) return truth;
  measured_ = truth;
  measured_.p += noise_.position_bias_m + randn3(noise_.position_sigma_m);
  measured_.v += noise_.velocity_bias_mps + randn3(noise_.velocity_sigma_mps);
  measured_.R = truth.R * math::exp_so3(randn3(noise_.attitude_sigma_rad));
  measured_.omega += noise_.rate_bias_radps + randn3(noise_.rate_sigma_radps);
  return measured_;
}

void StateNoiseInjector::estimator_input(const state::RigidBodyState& truth, estimation::WrenchEstimatorInput& in) {
  in.velocity_world_mps = truth.v;
  in.omega_body_radps = truth.omega;
  in.R_body_to_world = truth.R;
  if (!active_) return;
  in.velocity_world_mps += noise_.velocity_bias_mps + randn3(noise_.velocity_sigma_mps);
  in.omega_body_radps += noise_.rate_bias_radps + randn3(noise_.rate_sigma_radps);
  in.R_body_to_world = truth.R * math::exp_so3(randn3(noise_.attitude_sigma_rad));
}

Eigen::Vector3d StateNoiseInjector::randn3(double sigma) {
  return sigma > 0.0 ? Eigen::Vector3d(sigma * gauss_(rng_), sigma * gauss_(rng_), sigma * gauss_(rng_))
                     : Eigen::Vector3d::Zero();
}

RotorFaultSchedule::RotorFaultSchedule(std::vector<scenario::RotorFault> faults) : faults_(std::move(faults)) {
  std::sort(faults_.begin(), faults_.end(), [](const auto& a, const auto& b) { return a.start_s < b.start_s; });
}

void RotorFaultSchedule::apply_next(QuadrotorSim& plant) {
  const scenario::RotorFault& f = faults_[applied_++];
  effectiveness_(f.rotor) = f.effectiveness;
  plant.set_rotor_effectiveness(effectiveness_);
}

LidarFaultInjector::LidarFaultInjector(const scenario::LidarFaults& faults, const sensors::LidarParams& lidar,
                                       std::uint64_t seed)
    : faults_(faults), range_min_m_(lidar.range_min_m), range_max_m_(lidar.range_max_m), rng_(seed) {}

void LidarFaultInjector::corrupt(sensors::Scan& scan) {
  if (!active()) return;
  for (std::size_t b = 0; b < scan.size(); ++b) {
    const double u = unit_(rng_);
    if (u < faults_.dropout_fraction) {
      if (scan.is_return[b]) --scan.return_count;
      scan.is_return[b] = 0;
      scan.range_m[b] = INFINITY;
      scan.point_world_m[b].setConstant(NAN);
    } else if (u < faults_.dropout_fraction + faults_.spurious_fraction) {
      if (!scan.is_return[b]) ++scan.return_count;
      scan.is_return[b] = 1;
      scan.range_m[b] = range_min_m_ + (range_max_m_ - range_min_m_) * unit_(rng_);
      scan.point_world_m[b] = scan.origin_world_m + scan.range_m[b] * scan.direction_world[b];
    }
  }
}

}  // namespace geoflight::sim::detail
