// The single-precision online planning chain (force filter, stuck monitor, reference shaper,
// local-minimum escape, dynamic APF) against double over seeded random inputs and closed
// sequences of steps, within bounds counted from the operations of each step.
//
// Notation as tests/core/test_planning_float.cpp: u = 2^-24; a quantity reached through k
// roundings has a relative error of at most gamma_k = k u / (1 - k u) (Higham, lemma 3.1).
// The inputs are float numbers (the double code reads them exactly, widened through a volatile
// float), and where a parameter's rounding is a once-only change of the law the double run is
// given the float's rounded parameter. Over a sequence the per-step bound is carried through
// the step's own error propagation (a contraction for the filter, |A| of the linear shaper),
// so the bound grows with the step count exactly as the recursion allows. The double run's own
// round-off is 2^-29 times smaller and is added with the same counts in u_d = 2^-53.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/force_filter.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/planning/reference_shaper.hpp"
#include "geoflight/planning/stuck_monitor.hpp"

namespace gp = geoflight::planning;

namespace {

constexpr double kU = 0x1p-24;
constexpr double kUd = 0x1p-53;

/// Both builds' round-off through k roundings: the float one's and the double reference's.
double gamma_k(double k) { return k * kU / (1.0 - k * kU) + k * kUd / (1.0 - k * kUd); }

// GCC 12 at -O2/-O3 was seen to fold a float->double round trip; the volatile keeps the
// double reading exactly the float number.
double widen(float x) {
  volatile float stored = x;
  return stored;
}
Eigen::Vector3d widen(const Eigen::Vector3f& v) { return {widen(v.x()), widen(v.y()), widen(v.z())}; }

Eigen::Vector3f random_vector(std::mt19937& rng, double half_width) {
  std::uniform_real_distribution<double> d(-half_width, half_width);
  return Eigen::Vector3d(d(rng), d(rng), d(rng)).cast<float>();
}

}  // namespace

// ---- force filter, eq. (30) -----------------------------------------------------------------
// One step F_f <- (1 - a) F_f + a F: (1 - a) 1 rounding, its product 1, the sum 1 (3 for the
// old value's term); a F 1, the sum 1. With a the same float number in both builds (the
// schedule's float constants, a time that is a float number), the step's error is at most
// gamma_3 ((1 - a)|F_f| + a |F|), and an earlier error e is carried on as (1 - a) e (a
// contraction), so e_k <= (1 - a) e_{k-1} + delta_k, summed here step by step.
TEST(PlannersFloat, ForceFilterWithinItsRoundingCountOverASequence) {
  for (const gp::AlphaSchedule schedule : {gp::AlphaSchedule::constant(0.3), gp::AlphaSchedule::authors_waypoint()}) {
    std::mt19937 rng(7);
    gp::ForceFilterF ff(geoflight::unchecked, schedule);
    // The double filter with the float's constants: the schedule's rounding is not under test.
    const gp::AlphaLawT<float> lf(schedule);
    gp::AlphaSchedule sd = schedule;
    sd.alpha0 = widen(lf.alpha0), sd.rate_per_s = widen(lf.rate_per_s), sd.alpha_min = widen(lf.alpha_min);
    sd.alpha_max = widen(lf.alpha_max);
    gp::ForceFilter fd(geoflight::unchecked, sd);
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    double worst = 0.0;
    for (int k = 0; k < 4000; ++k) {
      const float t = static_cast<float>(k) / 128.0f;  // exact in both
      const Eigen::Vector3f F = random_vector(rng, 2.0);
      // The alpha each build uses: the float law's alpha(t) against the double law's at the
      // same t differs by its own 4 roundings (x, x x twice over, the clamp exact), which
      // moves the step by |da| |F - F_f|.
      const double a = sd.alpha(widen(t));
      const double da = gamma_k(4.0) * a;
      const Eigen::Vector3d prev = fd.value();
      const Eigen::Vector3f& vf = ff.update(F, t);
      const Eigen::Vector3d& vd = fd.update(widen(F), widen(t));
      const Eigen::Vector3d delta = gamma_k(3.0) * ((1.0 - a) * prev.cwiseAbs() + a * widen(F).cwiseAbs()) +
                                    da * (widen(F) - prev).cwiseAbs();
      // The float's (1 - a) is at most 1 - a + da, and |da| meets its own earlier error once more.
      e = (1.0 - a + 2.0 * da) * e + delta;
      for (int i = 0; i < 3; ++i) {
        const double err = std::abs(static_cast<double>(vf(i)) - vd(i));
        ASSERT_LE(err, e(i)) << "step " << k << " component " << i;
        if (e(i) > 0.0) worst = std::max(worst, err / e(i));
      }
    }
    std::printf("force filter: largest error %.3f of its bound\n", worst);
  }
}

// ---- stuck monitor --------------------------------------------------------------------------
// Only comparisons and differences. With thresholds, times and distances that are float
// numbers whose differences are exact (times on a 1/64 s grid, distances on a 2^-10 m grid
// below 32 m, thresholds dyadic), both builds compute the same numbers, so their decisions
// must agree at every step. With thresholds that round (the defaults), a float decision may
// legitimately flip where a difference is within a rounding of a threshold; that case is the
// APF law's rounding, not the monitor's.
TEST(PlannersFloat, StuckMonitorDecidesAsDoubleOnExactInputs) {
  gp::StuckParams p;
  p.min_force = 0.125;
  p.force_hold_s = 0.5;
  p.window_s = 2.0;
  p.min_progress_m = 0.0625;
  p.active_beyond_m = 1.0;
  gp::StuckMonitorF mf(p);
  gp::StuckMonitor md(p);
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> step(-24, 20), force(0, 2048);
  int dist_q = 20 * 1024, stuck = 0;
  mf.reset(0.0f, static_cast<float>(dist_q) / 1024.0f);
  md.reset(0.0, dist_q / 1024.0);
  const int n = 20000;
  for (int k = 1; k < n; ++k) {
    dist_q = std::clamp(dist_q + step(rng), 0, 31 * 1024);
    const float t = static_cast<float>(k) / 64.0f, d = static_cast<float>(dist_q) / 1024.0f;
    const float F = static_cast<float>(force(rng) / 2 * (k % 300 < 60 ? 0 : 1)) / 4096.0f;
    const bool sf = mf.update(t, d, F);
    const bool sd = md.update(widen(t), widen(d), widen(F));
    ASSERT_EQ(sf, sd) << "step " << k;
    if (sd) {
      ++stuck;
      mf.reset(t, d);
      md.reset(widen(t), widen(d));
    }
  }
  // Both outcomes occur, so the test can tell a monitor that never (or always) fires.
  EXPECT_GT(stuck, 10);
  EXPECT_LT(stuck, n / 10);
}

// ---- reference shaper -------------------------------------------------------------------------
// Unsaturated, a step is linear in x = (p, v, a, j) per axis: x' = A x + b v_cmd. Its float
// evaluation, counted per component (h = dt the same float number; the gains k1, k2, k3 are
// formed in double and rounded once, 1 rounding each):
//   s = k3 (k2 (k1 (v_cmd - v) - a) - j): 3 per level                          9
//   h2 = h h / 2: 1; h3 = h2 h / 3: 3; h4 = h3 h / 4: 4 (the halvings are exact)
//   j += s h: 9 + 1 + 1                                                         11
//   a += j h + s h2: 9 + 1 + 1 + 2                                              13
//   v += a h + j h2 + s h3: 9 + 3 + 1 + 2 (last term added once, then +=)      15
//   p += v h + a h2 + j h3 + s h4: 9 + 4 + 1 + 2                               16
// each relative to the magnitude |.| of its terms (the step evaluated on absolute values). An
// earlier error e is carried on as A e, so componentwise e' <= |A| e + delta, summed step by
// step. The test asserts that no saturation acted (|s| well below the snap bound, the other
// bounds infinite), the premise of the linear propagation.
namespace {

struct ShaperBound {
  Eigen::Matrix4d absA;
  double k1, k2, k3, h;
};

ShaperBound shaper_bound(const gp::ReferenceShaperParams& sp, double h) {
  const double tau = std::max(sp.time_constant_s(), 1e-6);
  ShaperBound b{Eigen::Matrix4d::Zero(), 1.0 / (3.0 * tau), 1.0 / tau, std::min(3.0 / tau, 1.0 / h), h};
  const double h2 = h * h / 2.0, h3 = h2 * h / 3.0, h4 = h3 * h / 4.0;
  const double sv = -b.k1 * b.k2 * b.k3, sa = -b.k2 * b.k3, sj = -b.k3;
  Eigen::Matrix4d A;
  A << 1.0, h + sv * h4, h2 + sa * h4, h3 + sj * h4,  //
      0.0, 1.0 + sv * h3, h + sa * h3, h2 + sj * h3,  //
      0.0, sv * h2, 1.0 + sa * h2, h + sj * h2,       //
      0.0, sv * h, sa * h, 1.0 + sj * h;
  b.absA = A.cwiseAbs();
  return b;
}

/// delta of one step from state (p, v, a, j) toward c, one axis.
Eigen::Vector4d shaper_step_delta(const ShaperBound& b, const Eigen::Vector4d& x, double c) {
  const double h = b.h, h2 = h * h / 2.0, h3 = h2 * h / 3.0, h4 = h3 * h / 4.0;
  const Eigen::Vector4d m = x.cwiseAbs();
  const double S = b.k3 * (b.k2 * (b.k1 * (std::abs(c) + m(1)) + m(2)) + m(3));
  return {gamma_k(16.0) * (m(0) + m(1) * h + m(2) * h2 + m(3) * h3 + S * h4),
          gamma_k(15.0) * (m(1) + m(2) * h + m(3) * h2 + S * h3), gamma_k(13.0) * (m(2) + m(3) * h + S * h2),
          gamma_k(11.0) * (m(3) + S * h)};
}

Eigen::Vector4d axis(const gp::ShapedReferenceF& x, int i) {
  return {widen(x.p(i)), widen(x.v(i)), widen(x.a(i)), widen(x.j(i))};
}
Eigen::Vector4d axis(const gp::ShapedReference& x, int i) { return {x.p(i), x.v(i), x.a(i), x.j(i)}; }

/// Runs both shapers from rest at p0 over the commands; asserts the propagated bound.
void compare_shapers(const std::vector<Eigen::Vector3f>& cmds, const Eigen::Vector3f& p0) {
  gp::ReferenceShaperParams sp;
  // tau = cbrt(2 / 8) s; acceleration and jerk unbounded, so only the snap could saturate, and a
  // step dv peaks at 4 dv m/s^4: the commands (changes below 1 m/s) keep well inside.
  sp.max_snap_mps4 = 8.0;
  sp.design_step_mps = 2.0;
  const float dt = 0.01f;
  gp::ReferenceShaperF sf(geoflight::unchecked, sp);
  gp::ReferenceShaper sd(geoflight::unchecked, sp);
  sf.reset(p0);
  sd.reset(widen(p0));
  const ShaperBound b = shaper_bound(sp, widen(dt));
  Eigen::Matrix<double, 4, 3> E = Eigen::Matrix<double, 4, 3>::Zero();
  double worst = 0.0;
  for (std::size_t k = 0; k < cmds.size(); ++k) {
    for (int i = 0; i < 3; ++i) E.col(i) = b.absA * E.col(i) + shaper_step_delta(b, axis(sf.state(), i), widen(cmds[k](i)));
    const gp::ShapedReferenceF& xf = sf.step(cmds[k], dt);
    const gp::ShapedReference& xd = sd.step(widen(cmds[k]), widen(dt));
    ASSERT_LT(xd.s.norm(), 0.9 * sp.max_snap_mps4) << "step " << k << ": saturated, the bound does not apply";
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector4d err = (axis(xf, i) - axis(xd, i)).cwiseAbs();
      for (int r = 0; r < 4; ++r) {
        ASSERT_LE(err(r), E(r, i)) << "step " << k << " axis " << i << " row " << r;
        if (E(r, i) > 0.0) worst = std::max(worst, err(r) / E(r, i));
      }
    }
  }
  std::printf("reference shaper: largest error %.3f of its bound over %zu steps\n", worst, cmds.size());
}

}  // namespace

TEST(PlannersFloat, ReferenceShaperWithinItsPropagatedBoundOnRandomCommands) {
  std::mt19937 rng(5);
  std::vector<Eigen::Vector3f> cmds;
  Eigen::Vector3f c = Eigen::Vector3f::Zero();
  for (int k = 0; k < 3000; ++k) {
    if (k % 40 == 0) c = random_vector(rng, 0.15);  // piecewise constant, below the design step
    cmds.push_back(c);
  }
  compare_shapers(cmds, Eigen::Vector3f(3.0f, -2.0f, -1.5f));
}

// ---- local-minimum escape -----------------------------------------------------------------
// The vortex, componentwise: t = (-f_y, f_x, 0) / n with n^2 a square and two sums (3), the
// root halving that and adding 1 (2.5), the quotient 1: 3.5. The weight w = (eta0 - eta) /
// (fade eta0): 3 (the double run gets the float's fade; the clamp only lowers it); |f_att|:
// 2.5; side w (exact), times g (1.5, exact) and times |f_att|: 2; times t_i: 1. In all
// 3.5 + 3 + 2.5 + 2 + 1 = 12. Detection sees exact inputs and must agree step for step.
TEST(PlannersFloat, EscapeVortexWithinItsRoundingCount) {
  gp::LocalMinimumParams p;
  p.vortex_gain = 1.5;
  p.fade_fraction = widen(0.2f);
  p.detect = {0.125, 0.5, 2.0, 0.0625, 1.0};
  gp::LocalMinimumEscapeCoreF cf(geoflight::unchecked, p);
  gp::LocalMinimumEscapeCore cd(geoflight::unchecked, p);
  // Drive both into escaping: a goal far off, no force, at a fixed point, for longer than the
  // hold; exact inputs, so both detect on the same step.
  const Eigen::Vector3f q0(1.0f, 2.0f, -3.0f), goal(20.0f, 2.0f, -3.0f);
  const Eigen::Vector3f f_rep(-0.75f, 0.125f, 0.0f);
  for (int k = 0; k <= 64; ++k) {
    const float t = static_cast<float>(k) / 64.0f;
    cf.update(t, q0, goal, -f_rep, f_rep);
    cd.update(widen(t), widen(q0), widen(goal), widen(Eigen::Vector3f(-f_rep)), widen(f_rep));
    ASSERT_EQ(cf.state(), cd.state()) << "step " << k;
  }
  ASSERT_TRUE(cd.escaping());
  ASSERT_EQ(cf.side(), cd.side());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> eta(0.0, 3.0);
  const float eta0 = 2.5f;
  double worst = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Vector3f fa = random_vector(rng, 1.0), fr = random_vector(rng, 3.0);
    const float e = static_cast<float>(eta(rng));
    const Eigen::Vector3f vf = cf.vortex(fa, fr, e, eta0);
    const Eigen::Vector3d vd = cd.vortex(widen(fa), widen(fr), widen(e), widen(eta0));
    for (int i = 0; i < 3; ++i) {
      const double err = std::abs(static_cast<double>(vf(i)) - vd(i));
      ASSERT_LE(err, gamma_k(12.0) * std::abs(vd(i))) << "sample " << n << " component " << i;
      if (vd(i) != 0.0) worst = std::max(worst, err / (gamma_k(12.0) * std::abs(vd(i))));
    }
  }
  std::printf("escape vortex: largest error %.3f of its bound\n", worst);
}

// ---- dynamic APF ------------------------------------------------------------------------------
// A run toward a goal past two spherical obstacles, the query point q_k a prescribed path (the
// vehicle's measured position, the same float numbers for both builds: the comparison is of the
// planner's per-step round-off, not of a closed loop's sensitivity to it). The source computes
// each obstacle's clearance and nearest point in double and hands both builds the same float
// numbers. Per step:
//   F: the APF law's count (tests/core/test_planning_float.cpp): attraction 11 roundings, each
//      repulsion (gamma - 1)(kappa + 1) + gamma + 1 + 6.5, each reaching F through N sums;
//   v = filter(F) with a constant alpha: e_v <- (1 - a) e_v + a B_F + gamma_3 (...), as above;
//   p_d = p_d + v dt: e_p <- e_p + dt e_v + gamma_2 (|p_d| + |v| dt).
// The shaper and filter are then run on the double run's v_d (rounded to float), as above.
namespace {

struct Sphere {
  Eigen::Vector3d c;
  double r;
};

gp::ObstacleInfluence influence(const Sphere& s, const Eigen::Vector3d& q, const gp::RepulsiveParams& rp) {
  gp::ObstacleInfluence o;
  const Eigen::Vector3d d = q - s.c;
  const double n = d.norm();
  o.eta_m = widen(static_cast<float>(n - s.r));
  o.nearest_m = widen(Eigen::Vector3f((s.c + d * (s.r / n)).cast<float>()));
  o.params = rp;
  return o;
}

struct SpheresD {
  const std::vector<Sphere>* spheres;
  gp::RepulsiveParams rp;
  void operator()(const Eigen::Vector3d& q, gp::RepulsionAccumulator& acc) const noexcept {
    for (const Sphere& s : *spheres) {
      const gp::ObstacleInfluence o = influence(s, q, rp);
      if (o.eta_m <= rp.eta0_m) acc.add(o);
    }
  }
};

struct SpheresF {
  const std::vector<Sphere>* spheres;
  gp::RepulsiveParams rp;
  gp::RepulsiveLawT<float> law;
  void operator()(const Eigen::Vector3f& q, gp::RepulsionAccumulatorF& acc) const noexcept {
    for (const Sphere& s : *spheres) {
      const gp::ObstacleInfluence o = influence(s, widen(q), rp);
      if (!(o.eta_m <= rp.eta0_m)) continue;
      gp::ObstacleInfluenceF f;
      f.eta_m = static_cast<float>(o.eta_m);
      f.nearest_m = o.nearest_m.cast<float>();
      f.params = law;
      acc.add(f);
    }
  }
};

double repulsion_roundings(double eta, const gp::RepulsiveParams& p) {
  const double kappa = (p.eta0_m + eta) / (p.eta0_m - eta);
  return (p.gamma - 1) * (kappa + 1.0) + p.gamma + 1.0 + 6.5;
}

}  // namespace

TEST(PlannersFloat, DynamicApfRunPastTwoObstaclesWithinItsPropagatedBound) {
  gp::DynamicApfParams p;
  p.apf.attractive = {widen(0.8f), widen(1.0f)};
  p.apf.repulsive = {widen(0.5f), widen(2.0f), 2};
  p.apf.eta_min_m = widen(0.05f);
  p.alpha = gp::AlphaSchedule::constant(0.25);  // exact in float
  p.goal_tolerance_m = 0.25;
  const std::vector<Sphere> spheres = {{{6.0, 2.2, -2.0}, 1.0}, {{11.0, -2.4, -2.0}, 1.2}};
  const SpheresD src_d{&spheres, p.apf.repulsive};
  const SpheresF src_f{&spheres, p.apf.repulsive, gp::RepulsiveLawT<float>(p.apf.repulsive)};
  gp::DynamicApfF pf(geoflight::unchecked, p);
  gp::DynamicApf pd(geoflight::unchecked, p);
  const Eigen::Vector3f start(0.0f, 0.0f, -2.0f), goal(18.0f, 0.0f, -2.0f);
  pf.reset(start, goal);
  pd.reset(widen(start), widen(goal));
  const float dt = 0.01f;
  const double a = 0.25, h = widen(dt);
  Eigen::Vector3d e_v = Eigen::Vector3d::Zero(), e_p = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3f> v_cmds;
  double worst = 0.0;
  int in_range_steps = 0;
  for (int k = 0; k < 2000; ++k) {
    // The path (to x = 15 m: the goal tolerance is never near, so the status is one branch): along x at 0.75 m/s, weaving in y between the obstacles.
    const double x = 0.0075 * k;
    const Eigen::Vector3f q = Eigen::Vector3d(x, 0.3 * std::sin(0.4 * x), -2.0).cast<float>();
    const Eigen::Vector3d qd = widen(q);
    const Eigen::Vector3d v_prev = pd.state().v_d;
    const gp::DesiredStateF& sf = pf.step(q, dt, src_f);
    const gp::DesiredState& sd = pd.step(qd, widen(dt), src_d);
    ASSERT_EQ(sf.force.obstacles_in_range, sd.force.obstacles_in_range) << "step " << k;
    ASSERT_EQ(sf.status, sd.status) << "step " << k;
    if (sd.force.obstacles_in_range > 0) ++in_range_steps;
    // B_F, the force's bound at this step.
    const double N = sd.force.obstacles_in_range;
    Eigen::Vector3d B = gamma_k(11.0 + N) * sd.force.attractive.cwiseAbs();
    for (const Sphere& s : spheres) {
      const gp::ObstacleInfluence o = influence(s, qd, p.apf.repulsive);
      if (!(o.eta_m <= p.apf.repulsive.eta0_m)) continue;
      const Eigen::Vector3d fr = gp::repulsive_force(qd, o, p.apf.eta_min_m);
      B += gamma_k(repulsion_roundings(std::max(o.eta_m, p.apf.eta_min_m), p.apf.repulsive) + N) * fr.cwiseAbs();
    }
    const Eigen::Vector3d F = sd.force.total;
    e_v = (1.0 - a) * e_v + a * B + gamma_k(3.0) * ((1.0 - a) * v_prev.cwiseAbs() + a * F.cwiseAbs());
    e_p = e_p + h * e_v + gamma_k(2.0) * (sd.p_d.cwiseAbs() + h * sd.v_d.cwiseAbs());
    for (int i = 0; i < 3; ++i) {
      const double ev = std::abs(widen(sf.v_d(i)) - sd.v_d(i)), ep = std::abs(widen(sf.p_d(i)) - sd.p_d(i));
      ASSERT_LE(ev, e_v(i)) << "step " << k << " component " << i;
      ASSERT_LE(ep, e_p(i)) << "step " << k << " component " << i;
      if (e_v(i) > 0.0) worst = std::max(worst, ev / e_v(i));
      if (e_p(i) > 0.0) worst = std::max(worst, ep / e_p(i));
    }
    v_cmds.push_back(sd.v_d.cast<float>());
  }
  EXPECT_GT(in_range_steps, 500);  // the path does pass the obstacles
  std::printf("dynamic APF: largest error %.3f of its bound\n", worst);
  // The shaper on the planner's v_d, as DynamicApf's shaped mode feeds it.
  compare_shapers(v_cmds, start);
}
