// The minimum-jerk trajectory and the APF force laws of the paper (section IV, eqs. 14-22),
// double versions. The force functions validate their parameter structs first (the C++ laws
// assume checked parameters), so a bad gain raises ValueError naming the field.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "fastcall.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace geoflight::python {
namespace py = pybind11;

namespace {

/// Points from an (N, 3) array or a sequence of 3-vectors (the conversion only; no maths).
std::vector<Eigen::Vector3d> to_points(const py::handle& obj, const char* field) {
  if (py::isinstance<py::array>(obj)) {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
    if (!a || a.ndim() != 2 || a.shape(1) != 3)
      throw py::value_error(std::string(field) + ": expected an (N, 3) array or a list of 3-vectors");
    std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(a.shape(0)));
    const auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) out[static_cast<std::size_t>(i)] = {r(i, 0), r(i, 1), r(i, 2)};
    return out;
  }
  try {
    return obj.cast<std::vector<Eigen::Vector3d>>();
  } catch (const py::cast_error&) {
    throw py::value_error(std::string(field) + ": expected an (N, 3) array or a list of 3-vectors");
  }
}

void bind_trajectory(py::module_& m) {
  using trajectory::MinJerkTrajectory;
  py::class_<MinJerkTrajectory> t(
      m, "MinJerkTrajectory",
      "Minimum-jerk trajectory through timed waypoints: piecewise quintic, C^4 at the interior knots, at "
      "rest (v = a = 0) at both ends. Positions are world NED (m), yaw in rad.");
  t.def(py::init([](std::vector<double> times_s, const py::object& positions_m, std::vector<double> yaw_rad) {
          return MinJerkTrajectory(std::move(times_s), to_points(positions_m, "positions_m"), yaw_rad);
        }),
        py::arg("times_s"), py::arg("positions_m"), py::arg_v("yaw_rad", std::vector<double>{}, "[]"),
        "times_s: strictly increasing t_k (s); positions_m: p_k (world NED, m), an (N, 3) array or a list of "
        "3-vectors; yaw_rad: psi_k (rad), empty (yaw 0 throughout) or one per waypoint, unwrapped so that "
        "each leg turns the short way. Raises ValueError naming the inconsistent field.")
      .def("start_time", &MinJerkTrajectory::start_time, "t_0, s")
      .def("end_time", &MinJerkTrajectory::end_time, "t_end, s")
      .def("num_waypoints", &MinJerkTrajectory::num_waypoints, "number of waypoints (knots)")
      .def("times", &MinJerkTrajectory::times, "the knot times, s (a list, copied)");
  // Called at every step of a Python loop: a fast-call method (fastcall.hpp).
  struct EvaluateTag;
  fastcall::def<EvaluateTag, MinJerkTrajectory>(
      t, "evaluate", std::array<const char*, 1>{"t"}, 1,
      [](MinJerkTrajectory& self, const std::array<PyObject*, 1>& arg) -> PyObject* {
        const double t_s = PyFloat_Check(arg[0]) ? PyFloat_AS_DOUBLE(arg[0]) : PyFloat_AsDouble(arg[0]);
        if (t_s == -1.0 && PyErr_Occurred()) return nullptr;
        return fastcall::recycled(self.evaluate(t_s));
      },
      "evaluate(self: geoflight._geoflight.MinJerkTrajectory, t: float) -> geoflight._geoflight.FlatReference\n\n"
      "FlatReference at time t (s): p, v, a, j, s (world NED) and yaw, yaw_rate, yaw_acc. Before the "
      "first and after the last time it holds that end point with zero derivatives.");
  copyable(t);
}

void bind_apf(py::module_& m) {
  using namespace planning;
  using Vector3 = Eigen::Vector3d;

  m.attr("kDefaultEtaMin_m") = kDefaultEtaMin_m;

  py::class_<AttractiveParams> a(m, "AttractiveParams",
                                 "Attractive gain k_a (eqs. 14-18) and the error norm at which f_a hands over "
                                 "to f_b (eq. 18).");
  a.def(py::init<>(), "k_a 0.8, switch distance 1 m (the paper)")
      .def(py::init([](double k_a, double d) { return AttractiveParams{k_a, d}; }), py::arg("k_a"),
           py::arg("switch_distance_m") = 1.0, "from its fields")
      .def_readwrite("k_a", &AttractiveParams::k_a, "attractive gain; f_a = k_a e, 1/s as a velocity command")
      .def_readwrite("switch_distance_m", &AttractiveParams::switch_distance_m,
                     "|e| (m) where eq. (18) switches; the paper uses 1 m")
      .def(
          "check", [](const AttractiveParams& p) { return check_result(p.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &AttractiveParams::validate, "raises ValueError naming the first offending field");
  copyable(a);

  py::class_<RepulsiveParams> r(m, "RepulsiveParams",
                                "Per-obstacle repulsion of eq. (19): gain k_r, range of influence eta0_m and "
                                "exponent gamma.");
  r.def(py::init<>(), "k_r 0.8, eta_0 2.5 m, gamma 3")
      .def(py::init([](double k_r, double eta0_m, int gamma) { return RepulsiveParams{k_r, eta0_m, gamma}; }),
           py::arg("k_r"), py::arg("eta0_m") = 2.5, py::arg("gamma") = 3, "from its fields")
      .def_readwrite("k_r", &RepulsiveParams::k_r, "repulsive gain k_r_i")
      .def_readwrite("eta0_m", &RepulsiveParams::eta0_m, "range of influence eta_0_i, m")
      .def_readwrite("gamma", &RepulsiveParams::gamma, "exponent, 2 or 3 (the authors flew 3)")
      .def(
          "check", [](const RepulsiveParams& p) { return check_result(p.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &RepulsiveParams::validate, "raises ValueError naming the first offending field");
  copyable(r);

  py::class_<ApfParams> ap(m, "ApfParams",
                           "Gains of the total force (eq. 22): attraction, the default repulsion and the eta "
                           "clamp of eq. (20).");
  ap.def(py::init<>(), "the defaults of AttractiveParams and RepulsiveParams, eta_min_m = kDefaultEtaMin_m")
      .def_readwrite("attractive", &ApfParams::attractive, "AttractiveParams")
      .def_readwrite("repulsive", &ApfParams::repulsive, "default RepulsiveParams (k_r, eta_0, gamma)")
      .def_readwrite("eta_min_m", &ApfParams::eta_min_m, "smallest eta used in eq. (20), m")
      .def(
          "check", [](const ApfParams& p) { return check_result(p.check()); },
          "None when valid, else the first offending field and what was expected")
      .def("validate", &ApfParams::validate, "raises ValueError naming the first offending field");
  copyable(ap);

  py::class_<ObstacleInfluence> o(m, "ObstacleInfluence",
                                  "One obstacle in range, as a geometry source sees it: its clearance and "
                                  "nearest point.");
  o.def(py::init<>(), "eta 0, nearest point at the origin, outside, default RepulsiveParams")
      .def(py::init([](double eta_m, const Vector3& nearest_m, bool inside, const RepulsiveParams& p) {
             ObstacleInfluence x;
             x.eta_m = eta_m;
             x.nearest_m = nearest_m;
             x.inside = inside;
             x.params = p;
             return x;
           }),
           py::arg("eta_m"), py::arg("nearest_m"), py::arg("inside") = false,
           py::arg_v("params", RepulsiveParams{}, "RepulsiveParams()"), "from its fields")
      .def_readwrite("eta_m", &ObstacleInfluence::eta_m, "eta_i: clearance from the vehicle to the obstacle, m")
      .def_readwrite("inside", &ObstacleInfluence::inside, "the vehicle's centre is inside the obstacle")
      .def_readwrite("params", &ObstacleInfluence::params, "this obstacle's RepulsiveParams");
  def_eigen(o, "nearest_m", &ObstacleInfluence::nearest_m, "q_obs: nearest point on the obstacle, world NED, m");
  copyable(o);

  py::class_<ApfForce> f(m, "ApfForce", "The terms of the total force, eq. (22) (world NED).");
  f.def(py::init<>(), "zero forces, no obstacle in range")
      .def_readwrite("min_eta_m", &ApfForce::min_eta_m, "smallest clearance in range, m (+inf if none)")
      .def_readwrite("inside", &ApfForce::inside, "the vehicle's centre is inside some obstacle")
      .def_readwrite("obstacles_in_range", &ApfForce::obstacles_in_range, "obstacles (or surface points) in range");
  def_eigen(f, "attractive", &ApfForce::attractive, "f_a or f_b of eq. (18)");
  def_eigen(f, "repulsive", &ApfForce::repulsive, "sum over i of f_r_i, eq. (20)");
  def_eigen(f, "total", &ApfForce::total, "F_total, eq. (22)");
  copyable(f);

  py::class_<SurfacePointSource> sps(
      m, "SurfacePointSource",
      "The authors' obstacle model: obstacles sampled into surface points (world NED, m), each point within "
      "eta_0 (+ the vehicle radius) treated as an obstacle of its own in eq. (22).");
  sps.def(py::init([](const py::object& points, const RepulsiveParams& p, double radius) {
            return SurfacePointSource(to_points(points, "points"), p, radius);
          }),
          py::arg("points"), py::arg_v("params", RepulsiveParams{}, "RepulsiveParams()"),
          py::arg("vehicle_radius_m") = 0.0,
          "points: an (N, 3) array or a list of 3-vectors. Raises ValueError naming the offending field.")
      .def("points", &SurfacePointSource::points, "the surface points, world NED, m (a list, copied)");
  copyable(sps);

  m.def("discretise_cylinder_surface",
        py::overload_cast<double, double, double, double, int, int, double>(&discretise_cylinder_surface),
        py::arg("x_m"), py::arg("y_m"), py::arg("radius_m"), py::arg("height_m"), py::arg("n_angles"),
        py::arg("n_heights"), py::arg("base_z_m") = 0.0,
        "Surface points of a vertical cylinder at (x, y) with its top at z = base_z - height (NED): n_angles "
        "around x n_heights from base to top. ValueError unless n_angles >= 1 and n_heights >= 2.");

  using V3 = const Vector3&;
  m.def("attractive_potential_quadratic",
        [](V3 q, V3 q_goal, double k_a) { return attractive_potential_quadratic(q, q_goal, k_a); }, py::arg("q"),
        py::arg("q_goal"),
        py::arg("k_a"), "U_a = 1/2 k_a |e|^2, eq. (14), e = q_goal - q (world NED, m)");
  m.def(
      "attractive_potential_conic",
      [](V3 q, V3 q_goal, double k_a) { return attractive_potential_conic(q, q_goal, k_a); }, py::arg("q"),
      py::arg("q_goal"), py::arg("k_a"), "U_b = k_a |e|, eq. (16), e = q_goal - q (world NED, m)");
  m.def(
      "attractive_potential",
      [](V3 q, V3 q_goal, const AttractiveParams& p) {
        p.validate();
        return attractive_potential(q, q_goal, p);
      },
      py::arg("q"), py::arg("q_goal"), py::arg_v("params", AttractiveParams{}, "AttractiveParams()"),
      "The potential whose negative gradient is eq. (18): eq. (14) inside the switch distance d, d * eq. (16) "
      "minus a constant outside (continuous and C^1 at |e| = d)");
  m.def(
      "attractive_force",
      [](V3 q, V3 q_goal, const AttractiveParams& p) -> Vector3 {
        p.validate();
        return attractive_force(q, q_goal, p);
      },
      py::arg("q"), py::arg("q_goal"), py::arg_v("params", AttractiveParams{}, "AttractiveParams()"),
      "Eq. (18): f_a = k_a e for |e| < d (eq. 15), f_b = k_a d e/|e| for |e| >= d (eq. 17), e = q_goal - q "
      "(world NED, m)");
  m.def(
      "repulsive_potential",
      [](double eta_m, const RepulsiveParams& p) {
        p.validate();
        return repulsive_potential(eta_m, p);
      },
      py::arg("eta_m"), py::arg_v("params", RepulsiveParams{}, "RepulsiveParams()"),
      "U_r_i, eq. (19), at clearance eta_m (m); zero beyond eta_0, +inf at eta <= 0 (not clamped)");
  m.def(
      "repulsive_magnitude",
      [](double eta_m, const RepulsiveParams& p, double eta_min_m) {
        p.validate();
        return repulsive_magnitude(eta_m, p, eta_min_m);
      },
      py::arg("eta_m"), py::arg_v("params", RepulsiveParams{}, "RepulsiveParams()"),
      py::arg("eta_min_m") = kDefaultEtaMin_m,
      "|f_r_i| = k_r / eta^2 (1/eta - 1/eta_0)^(gamma-1), eq. (20), with eta clamped from below at eta_min_m "
      "(m); zero beyond eta_0");
  m.def(
      "repulsive_force",
      [](V3 q, const ObstacleInfluence& o, double eta_min_m) -> Vector3 {
        o.params.validate();
        return repulsive_force(q, o, eta_min_m);
      },
      py::arg("q"), py::arg("obstacle"), py::arg("eta_min_m") = kDefaultEtaMin_m,
      "f_r_i = -grad U_r_i, eq. (20), for a vehicle at q (world NED, m): pushes away from the obstacle's "
      "nearest point (towards the outside when inside); zero on the surface itself");
  m.def(
      "total_force",
      [](V3 q, V3 q_goal, const ApfParams& p, const std::vector<ObstacleInfluence>& obstacles) {
        p.validate();
        for (const ObstacleInfluence& o : obstacles) o.params.validate();
        return total_force(q, q_goal, p, [&obstacles](const Vector3&, RepulsionAccumulator& acc) {
          for (const ObstacleInfluence& o : obstacles) acc.add(o);
        });
      },
      py::arg("q"), py::arg("q_goal"), py::arg("params"),
      py::arg_v("obstacles", std::vector<ObstacleInfluence>{}, "[]"),
      "F_total = f_a + sum_i f_r_i, eq. (22), over the given obstacles in range (world NED) -> ApfForce");
  m.def(
      "total_force",
      [](V3 q, V3 q_goal, const ApfParams& p, const SurfacePointSource& source) {
        p.validate();
        return total_force(q, q_goal, p, source);
      },
      py::arg("q"), py::arg("q_goal"), py::arg("params"), py::arg("source"),
      "F_total, eq. (22), with every surface point of `source` within reach as an obstacle -> ApfForce");
}

}  // namespace

void bind_planning(py::module_& m) {
  bind_trajectory(m);
  bind_apf(m);
}

}  // namespace geoflight::python
