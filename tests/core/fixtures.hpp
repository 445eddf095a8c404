#pragma once
// Fixtures the core tests share: the paper's Table III gains and random timed waypoints.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/model/quadrotor.hpp"
#include "geoflight/sim/aerodynamics.hpp"

namespace geoflight::test {

/// The ArDrone with products of inertia: a body whose free rotation is not about one axis.
inline model::QuadrotorParams asymmetric_body() {
  model::QuadrotorParams p = model::ardrone();
  p.inertia_kgm2 << 0.0347563, 0.002, -0.001,  //
      0.002, 0.0458929, 0.003,                   //
      -0.001, 0.003, 0.0977;
  return p;
}

/// Every aerodynamic model of the vehicle on: the ArDrone's rotor drag (RotorS), a body drag
/// ten times RotorPy's (so that it shows) and ground effect for 0.1 m rotors.
inline sim::AeroParams every_aero_model() {
  sim::AeroParams a;
  a.rotor_drag_Ns_per_m_rad = 8.06428e-5;
  a.body_drag_Ns2pm2 = Eigen::Vector3d(0.05, 0.05, 0.1);
  a.ground_effect_rotor_radius_m = 0.1;
  return a;
}

/// Table III of the paper.
inline control::GeometricGains table3() {
  control::GeometricGains g;
  g.K_p = Eigen::Vector3d(70, 70, 70);
  g.K_v = Eigen::Vector3d(6, 6, 6);
  g.K_R = Eigen::Vector3d(10, 10, 1.5);
  g.K_omega = Eigen::Vector3d(4, 5.2, 1.8);
  return g;
}

struct Waypoints {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<double> yaw;
};

/// n waypoints in a 6 m box, 0.3 .. 2 s apart (uneven), yaw steps below pi.
inline Waypoints random_waypoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), dt(0.3, 2.0);
  Waypoints w;
  double t = 1.0;
  for (int k = 0; k < n; ++k) {
    w.t.push_back(t);
    w.p.push_back(3.0 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    w.yaw.push_back(1.2 * u(rng));
    t += dt(rng);
  }
  return w;
}

}  // namespace geoflight::test
