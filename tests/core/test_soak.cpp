// Soak: one hour of simulated hover at 1 kHz (3.6e6 steps) with the whole inner loop in
// place, reference -> GeometricController -> Allocator -> QuadrotorSim (RK4) -> WrenchEstimator,
// under a gust (constant push plus two sinusoids). Over the hour:
//   - R stays on SO(3): ||R^T R - I||_F < 1e-12 after every step;
//   - the position error stays bounded, and is no larger in the last minute than in the first
//     settled one (nothing accumulates);
//   - the estimator does not drift: its force estimate averaged over the last minute equals
//     the true disturbance averaged over the same samples;
//   - memory does not grow: VmRSS after the loop is within a few hundred kB of before.
// Release: about 5 s. Under AddressSanitizer the hour is shortened to 10 simulated minutes
// (6e5 steps, the same checks), which keeps the sanitizer pass near 20 s.

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define GEOFLIGHT_SOAK_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GEOFLIGHT_SOAK_UNDER_ASAN 1
#endif
#endif

using namespace geoflight;

namespace {

#ifdef GEOFLIGHT_SOAK_UNDER_ASAN
constexpr long kSteps = 600'000;  // 10 min: ASan makes each step several times slower
#else
constexpr long kSteps = 3'600'000;  // 1 h at 1 kHz
#endif
constexpr double kDt = 1e-3;
constexpr long kMinute = 60'000;  // steps

/// Resident set size in kB, from /proc/self/status (-1 if unreadable).
long vm_rss_kb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace

TEST(Soak, OneHourHoverUnderGustsStaysOnSO3BoundedAndDriftFree) {
  const model::QuadrotorParams vehicle = model::ardrone();
  control::GeometricController controller(vehicle, control::ControllerParams{});
  const model::Allocator allocator(vehicle);
  sim::SimParams sp;
  sp.dt_s = kDt;
  sp.ground_enabled = false;
  // Ideal motors: the estimator is told the wrench the rotors really produce, so any offset
  // of its estimate is its own drift, not the motor lag.
  sp.motor_dynamics = false;
  sim::QuadrotorSim plant(vehicle, sp);

  // Gust: a steady push plus two sinusoids whose periods (5 s, 12 s) divide a minute, so
  // the true mean over the last minute is the steady part.
  sim::Disturbances gust;
  sim::DisturbanceTerm steady;
  steady.force_N = Eigen::Vector3d(0.4, -0.25, 0.1);
  steady.torque_Nm = Eigen::Vector3d(0.0, 0.0, 0.002);
  gust.add(steady);
  sim::DisturbanceTerm slow;
  slow.kind = sim::DisturbanceTerm::Kind::kSinusoid;
  slow.force_N = Eigen::Vector3d(1.0, 0.6, 0.3);
  slow.torque_Nm = Eigen::Vector3d(0.003, -0.002, 0.0);
  slow.frequency_hz = 0.2;
  gust.add(slow);
  sim::DisturbanceTerm fast;
  fast.kind = sim::DisturbanceTerm::Kind::kSinusoid;
  fast.force_N = Eigen::Vector3d(-0.3, 0.4, 0.0);
  fast.frequency_hz = 1.0 / 12.0;
  fast.phase_rad = 1.0;
  gust.add(fast);

  estimation::WrenchEstimatorParams ep;
  ep.mass_kg = vehicle.mass_kg;
  ep.inertia_kgm2 = vehicle.inertia_kgm2;
  ep.gravity_mps2 = vehicle.gravity_mps2;
  ep.order = 2;
  ep.cutoff_radps = 8.0;
  ep.nominal_dt_s = kDt;
  estimation::WrenchEstimator estimator(ep);

  state::FlatReference ref;
  ref.p = Eigen::Vector3d(0.0, 0.0, -2.0);
  ref.yaw = 0.3;
  state::RigidBodyState x0;
  x0.p = ref.p;
  x0.rotor_speed_radps = allocator.allocate(state::Wrench{vehicle.mass_kg * vehicle.gravity_mps2, {}}).speed_radps;
  plant.reset(x0);
  estimator.reset(x0.v, x0.omega, x0.R);

  double max_so3_error = 0.0, max_error_first = 0.0, max_error_last = 0.0, max_error = 0.0;
  Eigen::Vector3d est_sum = Eigen::Vector3d::Zero(), true_sum = Eigen::Vector3d::Zero();
  long rss_before = -1;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < kSteps; ++k) {
    if (k == 1000) rss_before = vm_rss_kb();  // after the first steps have touched their pages
    const state::RigidBodyState& x = plant.state();
    const control::ControllerOutput& out = controller.update(x, ref);
    const model::AllocationResult a = allocator.allocate(out.wrench);
    const double t = plant.time_s();
    plant.step(a.speed_radps, gust);

    const state::RigidBodyState& y = plant.state();
    estimation::WrenchEstimatorInput in;
    in.velocity_world_mps = y.v;
    in.omega_body_radps = y.omega;
    in.R_body_to_world = y.R;
    in.thrust_N = a.achieved.u_T_N;
    in.torque_body_Nm = a.achieved.tau_Nm;
    estimator.update(in, kDt);

    const double so3 = (y.R.transpose() * y.R - Eigen::Matrix3d::Identity()).norm();
    if (so3 > max_so3_error) max_so3_error = so3;
    const double e = (y.p - ref.p).norm();
    if (e > max_error) max_error = e;
    if (k >= kMinute && k < 2 * kMinute && e > max_error_first) max_error_first = e;
    if (k >= kSteps - kMinute) {
      if (e > max_error_last) max_error_last = e;
      est_sum += estimator.force_world_N();
      // The true mean external force over the step, by Simpson's rule on the disturbance.
      const state::ExternalWrench w0 = gust(t, y), wm = gust(t + 0.5 * kDt, y), w1 = gust(t + kDt, y);
      true_sum += (w0.f_e_N + 4.0 * wm.f_e_N + w1.f_e_N) / 6.0;
    }
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const long rss_after = vm_rss_kb();

  const Eigen::Vector3d est_mean = est_sum / static_cast<double>(kMinute);
  const Eigen::Vector3d true_mean = true_sum / static_cast<double>(kMinute);
  std::printf("soak: %ld steps (%.0f s simulated) in %.1f s; max ||R^T R - I|| %.2e; max |e_p| %.4f m "
              "(minute 2: %.4f, last minute: %.4f); last-minute mean force estimate [%.5f %.5f %.5f] N, true "
              "[%.5f %.5f %.5f] N; VmRSS %ld -> %ld kB\n",
              kSteps, kSteps * kDt, wall_s, max_so3_error, max_error, max_error_first, max_error_last, est_mean.x(),
              est_mean.y(), est_mean.z(), true_mean.x(), true_mean.y(), true_mean.z(), rss_before, rss_after);

  EXPECT_LT(max_so3_error, 1e-12);
  EXPECT_TRUE(plant.state().all_finite());
  EXPECT_LT(max_error, 0.6) << "hover left a 0.6 m ball (0.44 m expected)";
  EXPECT_LT(max_error_last, 1.05 * max_error_first + 1e-3) << "the error grew over the hour";
  EXPECT_EQ(estimator.status(), estimation::EstimatorStatus::kOk);
  EXPECT_EQ(estimator.rejected_samples(), 0u);
  EXPECT_LT((est_mean - true_mean).norm(), 5e-3) << "the force estimate drifted";
  EXPECT_NEAR(true_mean.x(), steady.force_N.x(), 1e-6);  // the gust is what it was meant to be
  ASSERT_GT(rss_before, 0);
  ASSERT_GT(rss_after, 0);
  EXPECT_LT(rss_after - rss_before, 300) << "VmRSS grew by " << rss_after - rss_before << " kB";
}
