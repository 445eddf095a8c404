// Errors without exceptions (core/param_error.hpp): every core parameter struct's check()
// accepts the defaults (or the paper's values) and names each bad field; every class's
// create() refuses what its check() refuses, with the same error, and the throwing
// conveniences say "<where>: <field> <message>".

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/butterworth.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/flight_envelope.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/force_filter.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/planning/reference_shaper.hpp"
#include "geoflight/planning/stuck_monitor.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/trajectory/feasible_timing.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace gf = geoflight;
using gf::ParamError;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One bad value: what to spoil and the field (and struct) the check must name.
template <class P>
struct Bad {
  const char* field;
  std::function<void(P&)> spoil;
  const char* where = nullptr;  ///< nullptr: the struct's own
};

template <class P>
void expect_each_rejected(const P& good, const char* where, const std::vector<Bad<P>>& cases) {
  ASSERT_FALSE(good.check()) << gf::describe(good.check());
  for (const Bad<P>& c : cases) {
    P p = good;
    c.spoil(p);
    const ParamError e = p.check();
    ASSERT_TRUE(e) << c.field << ": accepted";
    EXPECT_STREQ(e.field, c.field);
    EXPECT_STREQ(e.where, c.where ? c.where : where) << c.field;
    ASSERT_NE(e.message, nullptr);
    EXPECT_GT(std::string(e.message).size(), 3u) << c.field;
    EXPECT_THROW(p.validate(), std::invalid_argument) << c.field;
  }
}

gf::estimation::WrenchEstimatorParams wrench_params() {
  gf::estimation::WrenchEstimatorParams p;
  p.mass_kg = 1.52;
  p.inertia_kgm2 = gf::model::ardrone().inertia_kgm2;
  p.order = 2;
  p.cutoff_radps = 8.0;
  return p;
}

gf::planning::ReferenceShaperParams shaper_params() {
  gf::planning::ReferenceShaperParams p;
  p.max_acceleration_mps2 = 3.0;
  p.max_jerk_mps3 = 20.0;
  p.max_snap_mps4 = 100.0;
  return p;
}

}  // namespace

TEST(ParamCheck, Vehicle) {
  using P = gf::model::QuadrotorParams;
  expect_each_rejected<P>(gf::model::ardrone(), "vehicle", {
      {"mass_kg", [](P& p) { p.mass_kg = 0.0; }},
      {"mass_kg", [](P& p) { p.mass_kg = kNaN; }},
      {"gravity_mps2", [](P& p) { p.gravity_mps2 = -9.81; }},
      {"inertia_kgm2", [](P& p) { p.inertia_kgm2(0, 1) = 0.01; }},
      {"inertia_kgm2", [](P& p) { p.inertia_kgm2(2, 2) = -1.0; }},
      {"rotors[2].angle_rad", [](P& p) { p.rotors[2].angle_rad = kInf; }},
      {"rotors[0].arm_length_m", [](P& p) { p.rotors[0].arm_length_m = 0.0; }},
      {"rotors[1].spin_direction", [](P& p) { p.rotors[1].spin_direction = 0; }},
      {"rotors[3].c_T", [](P& p) { p.rotors[3].c_T = -1.0; }},
      {"rotors[0].c_Q_over_c_T_m", [](P& p) { p.rotors[0].c_Q_over_c_T_m = kNaN; }},
      {"rotors[1].speed_min_radps", [](P& p) { p.rotors[1].speed_min_radps = -1.0; }},
      {"rotors[2].speed_max_radps", [](P& p) { p.rotors[2].speed_max_radps = 0.0; }},
      {"rotors[3].speed_max_radps", [](P& p) { p.rotors[3].speed_max_radps = kInf; }},
      {"rotors[2].spin_up_time_constant_s", [](P& p) { p.rotors[2].spin_up_time_constant_s = -0.1; }},
      {"rotors[3].spin_down_time_constant_s", [](P& p) { p.rotors[3].spin_down_time_constant_s = kInf; }},
      {"rotors", [](P& p) { for (auto& r : p.rotors) r.angle_rad = 0.0; }},
  });
  EXPECT_FALSE(gf::model::plus_layout().check());
}

TEST(ParamCheck, Controller) {
  using P = gf::control::ControllerParams;
  P table3;
  table3.gains = gf::test::table3();
  EXPECT_FALSE(table3.check());
  expect_each_rejected<P>(P{}, "controller", {
      {"gains.K_p", [](P& p) { p.gains.K_p.y() = -6.0; }},
      {"gains.K_v", [](P& p) { p.gains.K_v.z() = kNaN; }},
      {"gains.K_R", [](P& p) { p.gains.K_R.x() = 0.0; }},
      {"gains.K_omega", [](P& p) { p.gains.K_omega.z() = kInf; }},
      {"outer_rate_hz", [](P& p) { p.outer_rate_hz = 0.0; }},
      {"inner_rate_hz", [](P& p) { p.inner_rate_hz = kInf; }},
      {"max_approach_speed_mps", [](P& p) { p.max_approach_speed_mps = 0.0; }},
      {"max_velocity_error_mps", [](P& p) { p.max_velocity_error_mps = -1.0; }},
      {"max_tilt_rad", [](P& p) { p.max_tilt_rad = 1.6; }},
      {"thrust_min_N", [](P& p) { p.thrust_min_N = kInf; }},
      {"thrust_max_N", [](P& p) { p.thrust_max_N = -1.0; }},
      {"torque_max_Nm", [](P& p) { p.torque_max_Nm.z() = kNaN; }},
  });
}

TEST(ParamCheck, FlightEnvelope) {
  using P = gf::model::FlightEnvelopeParams;
  expect_each_rejected<P>(P{}, "flight envelope", {
      {"thrust_fraction", [](P& p) { p.thrust_fraction = 0.0; }},
      {"thrust_fraction", [](P& p) { p.thrust_fraction = 1.5; }},
      {"torque_fraction", [](P& p) { p.torque_fraction = kNaN; }},
      {"max_tilt_rad", [](P& p) { p.max_tilt_rad = 0.0; }},
      {"max_acceleration_mps2", [](P& p) { p.max_acceleration_mps2 = -1.0; }},
      {"max_jerk_mps3", [](P& p) { p.max_jerk_mps3 = kNaN; }},
      {"max_snap_mps4", [](P& p) { p.max_snap_mps4 = -1.0; }},
  });
}

TEST(ParamCheck, Estimators) {
  using M = gf::estimation::MassEstimatorParams;
  M mass;
  mass.nominal_mass_kg = 1.52;
  EXPECT_TRUE(M{}.check());  // no nominal mass by default: it must be given
  expect_each_rejected<M>(mass, "MassEstimatorParams", {
      {"nominal_mass_kg", [](M& p) { p.nominal_mass_kg = kNaN; }},
      {"gravity_mps2", [](M& p) { p.gravity_mps2 = 0.0; }},
      {"window_s", [](M& p) { p.window_s = -1.0; }},
      {"tolerance_kg", [](M& p) { p.tolerance_kg = kInf; }},
  });
  using W = gf::estimation::WrenchEstimatorParams;
  W authors = wrench_params();  // the authors' order-1 K_1 = 8 design
  authors.order = 1;
  authors.cutoff_radps = 0.0;
  authors.gains[0] = 8.0;
  EXPECT_FALSE(authors.check());
  expect_each_rejected<W>(wrench_params(), "WrenchEstimatorParams", {
      {"mass_kg", [](W& p) { p.mass_kg = 0.0; }},
      {"inertia_kgm2", [](W& p) { p.inertia_kgm2(0, 1) = 0.01; }},
      {"inertia_kgm2", [](W& p) { p.inertia_kgm2(2, 2) = -1.0; }},
      {"gravity_mps2", [](W& p) { p.gravity_mps2 = kNaN; }},
      {"order", [](W& p) { p.order = 0; }},
      {"order", [](W& p) { p.order = gf::estimation::kMaxEstimatorOrder + 1; }},
      {"nominal_dt_s", [](W& p) { p.nominal_dt_s = -1e-3; }},
      {"cutoff_radps", [](W& p) { p.cutoff_radps = kInf; }},
      {"gains", [](W& p) { p.gains[0] = 3.0; }},  // and a cut-off
      {"gains", [](W& p) { p.cutoff_radps = 0.0; }},
      {"gains", [](W& p) { p.order = 3, p.cutoff_radps = 0.0, p.gains = {10.0, 1.0, 1.0}; }},  // not Hurwitz
  });
}

TEST(ParamCheck, ApfForces) {
  using A = gf::planning::ApfParams;
  expect_each_rejected<A>(A{}, "ApfParams", {
      {"k_a", [](A& p) { p.attractive.k_a = 0.0; }, "AttractiveParams"},
      {"switch_distance_m", [](A& p) { p.attractive.switch_distance_m = kInf; }, "AttractiveParams"},
      {"k_r", [](A& p) { p.repulsive.k_r = kNaN; }, "RepulsiveParams"},
      {"eta0_m", [](A& p) { p.repulsive.eta0_m = -1.0; }, "RepulsiveParams"},
      {"gamma", [](A& p) { p.repulsive.gamma = 4; }, "RepulsiveParams"},
      {"eta_min_m", [](A& p) { p.eta_min_m = 3.0; }},
      {"eta_min_m", [](A& p) { p.eta_min_m = 0.0; }},
  });
  using F = gf::planning::AlphaSchedule;
  EXPECT_FALSE(F::authors_1khz().check());
  EXPECT_FALSE(F::off().check());
  EXPECT_TRUE(F::constant(1.5).check());
  expect_each_rejected<F>(F::authors_waypoint(), "AlphaSchedule", {
      {"alpha_min", [](F& p) { p.alpha_min = 0.0; }},
      {"alpha_max", [](F& p) { p.alpha_max = 2.0; }},
      {"alpha_max", [](F& p) { p.alpha_max = p.alpha_min / 2; }},
      {"alpha0", [](F& p) { p.alpha0 = 0.0; }},
      {"rate_per_s", [](F& p) { p.rate_per_s = -1.0; }},
  });
}

TEST(ParamCheck, Planners) {
  using S = gf::planning::StuckParams;
  expect_each_rejected<S>(S{}, "StuckParams", {
      {"min_force", [](S& p) { p.min_force = -1.0; }},
      {"force_hold_s", [](S& p) { p.force_hold_s = kNaN; }},
      {"window_s", [](S& p) { p.window_s = 0.0; }},
      {"min_progress_m", [](S& p) { p.min_progress_m = -1.0; }},
      {"active_beyond_m", [](S& p) { p.active_beyond_m = kNaN; }},
  });
  using L = gf::planning::LocalMinimumParams;
  expect_each_rejected<L>(L{}, "LocalMinimumParams", {
      {"window_s", [](L& p) { p.detect.window_s = 0.0; }, "StuckParams"},
      {"vortex_gain", [](L& p) { p.vortex_gain = kInf; }},
      {"fade_fraction", [](L& p) { p.fade_fraction = 1.5; }},
      {"release_distance_m", [](L& p) { p.release_distance_m = -1.0; }},
      {"escape_timeout_s", [](L& p) { p.escape_timeout_s = 0.0; }},
      {"max_side_flips", [](L& p) { p.max_side_flips = -1; }},
      {"default_side", [](L& p) { p.default_side = 0; }},
      {"probe_distance_m", [](L& p) { p.probe_distance_m = kNaN; }},
  });
  using R = gf::planning::ReferenceShaperParams;
  expect_each_rejected<R>(shaper_params(), "reference shaper", {
      {"max_acceleration_mps2", [](R& p) { p.max_acceleration_mps2 = 0.0; }},
      {"max_jerk_mps3", [](R& p) { p.max_jerk_mps3 = kNaN; }},
      {"max_snap_mps4", [](R& p) { p.max_snap_mps4 = -1.0; }},
      {"design_step_mps", [](R& p) { p.design_step_mps = kInf; }},
  });
  using O = gf::planning::OfflinePlannerParams;
  expect_each_rejected<O>(O{}, "OfflinePlannerParams", {
      {"eta_min_m", [](O& p) { p.apf.eta_min_m = 5.0; }, "ApfParams"},
      {"alpha_max", [](O& p) { p.alpha.alpha_max = 2.0; }, "AlphaSchedule"},
      {"window_s", [](O& p) { p.stuck.window_s = 0.0; }, "StuckParams"},
      {"default_side", [](O& p) { p.escape_params.default_side = 2; }, "LocalMinimumParams"},
      {"reference_clearance_m", [](O& p) { p.reference_clearance_m = kNaN; }},
      {"ground_clearance_m", [](O& p) { p.ground_clearance_m = -1.0; }},
      {"dt_s", [](O& p) { p.dt_s = 0.0; }},
      {"goal_tolerance_m", [](O& p) { p.goal_tolerance_m = 0.0; }},
      {"max_speed_mps", [](O& p) { p.max_speed_mps = kNaN; }},
      {"max_iterations", [](O& p) { p.max_iterations = 0; }},
      {"max_time_s", [](O& p) { p.max_time_s = 0.0; }},
  });
  using D = gf::planning::DynamicApfParams;
  expect_each_rejected<D>(D{}, "DynamicApfParams", {
      {"k_r", [](D& p) { p.apf.repulsive.k_r = 0.0; }, "RepulsiveParams"},
      {"design_step_mps", [](D& p) { p.shaper = shaper_params(), p.shaper.design_step_mps = 0.0; }, "reference shaper"},
      {"goal_tolerance_m", [](D& p) { p.goal_tolerance_m = -1.0; }},
      {"max_speed_mps", [](D& p) { p.max_speed_mps = 0.0; }},
      {"max_iterations", [](D& p) { p.max_iterations = 0; }},
      {"max_time_s", [](D& p) { p.max_time_s = kNaN; }},
      {"reference_clearance_m", [](D& p) { p.reference_clearance_m = kNaN; }},
      {"ground_clearance_m", [](D& p) { p.ground_clearance_m = kNaN; }},
      {"max_lead_m", [](D& p) { p.max_lead_m = 0.0; }},
  });
  D disabled_shaper;  // a disabled shaper's design step is not used, so not checked
  disabled_shaper.shaper.design_step_mps = 0.0;
  EXPECT_FALSE(disabled_shaper.check());
}

TEST(ParamCheck, Simulator) {
  using S = gf::sim::SimParams;
  expect_each_rejected<S>(S{}, "simulator", {
      {"dt_s", [](S& p) { p.dt_s = 0.0; }},
      {"dt_s", [](S& p) { p.dt_s = 0.2; }},
  });
  using T = gf::sim::DisturbanceTerm;
  expect_each_rejected<T>(T{}, "disturbances", {
      {"end_s", [](T& p) { p.start_s = 2.0, p.end_s = 1.0; }},
      {"force_N", [](T& p) { p.force_N.x() = kNaN; }},
      {"torque_Nm", [](T& p) { p.torque_Nm.y() = kInf; }},
      {"wind_mps", [](T& p) { p.wind_mps.z() = kNaN; }},
      {"frequency_hz", [](T& p) { p.frequency_hz = kInf; }},
      {"drag_coefficient_Ns2pm2", [](T& p) { p.drag_coefficient_Ns2pm2 = -1.0; }},
  });
}

TEST(ParamCheck, Waypoints) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero(), one = Eigen::Vector3d::Ones();
  struct Case {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> p;
    std::vector<double> yaw;
    const char* field;
  };
  const std::vector<Case> cases = {
      {{0.0}, {z}, {}, "times_s"},
      {{0.0, 1.0}, {z}, {}, "positions_m"},
      {{0.0, 1.0}, {z, one}, {0.0}, "yaw_rad"},
      {{0.0, kNaN}, {z, one}, {}, "times_s"},
      {{0.0, 1.0}, {z, Eigen::Vector3d::Constant(kNaN)}, {}, "positions_m"},
      {{0.0, 1.0}, {z, one}, {0.0, kInf}, "yaw_rad"},
      {{1.0, 1.0}, {z, one}, {}, "times_s"},
  };
  EXPECT_FALSE(gf::trajectory::MinJerkTrajectory::check({0.0, 1.0}, {z, one}, {0.0, 1.0}));
  for (const Case& c : cases) {
    ParamError e;
    EXPECT_FALSE(gf::trajectory::MinJerkTrajectory::create(c.t, c.p, c.yaw, e)) << c.field;
    EXPECT_STREQ(e.field, c.field);
    EXPECT_STREQ(e.where, "MinJerkTrajectory");
  }
}

// The no-throw path: create() gives no object and the check's error; a valid one is usable.
TEST(ParamCheck, CreateReportsTheErrorWithoutThrowing) {
  const gf::model::QuadrotorParams v = gf::model::ardrone();
  gf::model::QuadrotorParams heavy_rotorless = v;
  heavy_rotorless.mass_kg = -1.0;
  ParamError e;

  EXPECT_TRUE(gf::model::Allocator::create(v, e) && !e);
  EXPECT_FALSE(gf::model::Allocator::create(heavy_rotorless, e));
  EXPECT_STREQ(e.field, "mass_kg");

  gf::control::ControllerParams cp;
  auto controller = gf::control::GeometricController::create(v, cp, e);
  ASSERT_TRUE(controller);
  EXPECT_FALSE(e);
  gf::state::RigidBodyState x;
  controller->update_outer(x, gf::state::FlatReference{});
  EXPECT_TRUE(controller->update_inner(x).wrench.tau_Nm.allFinite());
  cp.thrust_min_N = 100.0;  // above the rotors' total: no thrust range left
  EXPECT_FALSE(gf::control::GeometricController::create(v, cp, e));
  EXPECT_STREQ(e.field, "thrust_max_N");
  EXPECT_STREQ(e.where, "controller");
  EXPECT_FALSE(gf::control::GeometricController::create(heavy_rotorless, gf::control::ControllerParams{}, e));
  EXPECT_STREQ(e.where, "vehicle");

  gf::estimation::WrenchEstimatorParams wp = wrench_params();
  EXPECT_TRUE(gf::estimation::WrenchEstimator::create(wp, e));
  wp.cutoff_radps = 1e300;  // valid params, but the Butterworth coefficients overflow
  EXPECT_FALSE(wp.check());
  EXPECT_FALSE(gf::estimation::WrenchEstimator::create(wp, e));
  EXPECT_STREQ(e.field, "coefficients");
  EXPECT_FALSE(gf::estimation::MassEstimator::create(gf::estimation::MassEstimatorParams{}, e));
  EXPECT_STREQ(e.field, "nominal_mass_kg");

  EXPECT_FALSE(gf::planning::ForceFilter::create(gf::planning::AlphaSchedule::constant(1.5), e));
  EXPECT_STREQ(e.field, "alpha_max");
  gf::planning::ReferenceShaperParams sp = shaper_params();
  sp.max_snap_mps4 = 0.0;
  EXPECT_FALSE(gf::planning::ReferenceShaper::create(sp, e));
  EXPECT_STREQ(e.field, "max_snap_mps4");
  gf::planning::LocalMinimumParams lp;
  lp.vortex_gain = 0.0;
  EXPECT_FALSE(gf::planning::LocalMinimumEscapeCore::create(lp, e));
  EXPECT_STREQ(e.field, "vortex_gain");
  gf::planning::DynamicApfParams dp;
  dp.max_lead_m = 0.0;
  EXPECT_FALSE(gf::planning::DynamicApf::create(dp, e));
  EXPECT_STREQ(e.field, "max_lead_m");
  EXPECT_TRUE(gf::planning::DynamicApf::create(gf::planning::DynamicApfParams{}, e));
  gf::planning::OfflinePlannerParams op;
  op.dt_s = kNaN;
  EXPECT_FALSE(gf::planning::OfflineApfPlanner::create(op, e));
  EXPECT_STREQ(e.field, "dt_s");
  EXPECT_FALSE(gf::planning::SurfacePointSource::create({}, gf::planning::RepulsiveParams{}, -1.0, e));
  EXPECT_STREQ(e.field, "vehicle_radius_m");
  const auto no_obstacles = [](const Eigen::Vector3d&, gf::planning::RepulsionAccumulator&) noexcept {};
  gf::planning::ApfParams ap;
  ap.eta_min_m = 10.0;
  EXPECT_FALSE(gf::planning::LocalMinimumEscape<decltype(no_obstacles) const>::create(no_obstacles, ap, {}, e));
  EXPECT_STREQ(e.field, "eta_min_m");
  EXPECT_TRUE(gf::planning::discretise_cylinder_surface(0, 0, 1, 2, 9, 1, 0.0, e).empty());
  EXPECT_STREQ(e.field, "n_heights");

  gf::sim::SimParams simp;
  simp.dt_s = 1.0;
  EXPECT_FALSE(gf::sim::QuadrotorSim::create(v, simp, e));
  EXPECT_STREQ(e.field, "dt_s");
  gf::sim::Disturbances d;
  for (int i = 0; i < gf::sim::Disturbances::kMaxTerms; ++i) ASSERT_TRUE(d.add(gf::sim::DisturbanceTerm{}, e));
  EXPECT_FALSE(d.add(gf::sim::DisturbanceTerm{}, e));
  EXPECT_STREQ(e.field, "terms");
  EXPECT_EQ(d.size(), gf::sim::Disturbances::kMaxTerms);

  EXPECT_FALSE(gf::estimation::butterworth_coefficients(9, 1.0, e));
  EXPECT_STREQ(e.field, "order");
  EXPECT_FALSE(gf::estimation::is_hurwitz(0, gf::estimation::PolyCoefficients{}));
  gf::model::FlightEnvelopeParams fp;
  EXPECT_TRUE(gf::model::flight_envelope(v, fp, e));
  fp.thrust_fraction = 0.0;
  EXPECT_FALSE(gf::model::flight_envelope(v, fp, e));
  EXPECT_STREQ(e.field, "thrust_fraction");
  gf::model::FlightEnvelope env = *gf::model::flight_envelope(v, gf::model::FlightEnvelopeParams{}, e);
  env.max_jerk_mps3 = 0.0;
  EXPECT_FALSE(gf::trajectory::fit_within_envelope({0.0, 1.0}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, {},
                                                   v, env, e));
  EXPECT_STREQ(e.field, "envelope.max_jerk_mps3");
}

// Where exceptions exist, the constructors throw what describe() says.
TEST(ParamCheck, ThrowingConvenienceSaysWhereFieldAndMessage) {
  gf::model::QuadrotorParams v = gf::model::ardrone();
  v.mass_kg = 0.0;
  EXPECT_EQ(gf::describe(v.check()), "vehicle: mass_kg must be a positive number");
  EXPECT_EQ(gf::describe(ParamError{}), "");
  try {
    gf::control::GeometricController c(v, gf::control::ControllerParams{});
    FAIL() << "an invalid vehicle was accepted";
  } catch (const std::invalid_argument& ex) {
    EXPECT_STREQ(ex.what(), "vehicle: mass_kg must be a positive number");
  }
  gf::control::ControllerParams cp;
  cp.gains.K_R.x() = 0.0;
  EXPECT_EQ(gf::describe(cp.check()), "controller: gains.K_R must be positive and finite");
}
