#pragma once
// What the firmware example measures besides the flight: the RAM of each core object (it
// lives in the caller's storage: static or on the stack, never on a heap) and the estimator's
// cost per update. The code size of each part comes from size_*.cpp, one translation unit
// per part, measured with arm-none-eabi-size.

#include <cstddef>
#include <optional>

#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/quadrotor.hpp"

namespace units {

inline constexpr std::size_t kControllerBytes = sizeof(geoflight::control::GeometricController);
inline constexpr std::size_t kControllerFloatBytes = sizeof(geoflight::control::GeometricControllerF);
inline constexpr std::size_t kAllocatorBytes = sizeof(geoflight::model::Allocator);
inline constexpr std::size_t kAllocatorFloatBytes = sizeof(geoflight::model::AllocatorF);
inline constexpr std::size_t kWrenchEstimatorBytes = sizeof(geoflight::estimation::WrenchEstimator);
inline constexpr std::size_t kWrenchEstimatorFloatBytes = sizeof(geoflight::estimation::WrenchEstimatorF);
inline constexpr std::size_t kMassEstimatorBytes = sizeof(geoflight::estimation::MassEstimator);
inline constexpr std::size_t kMassEstimatorFloatBytes = sizeof(geoflight::estimation::MassEstimatorF);

/// The ArDrone hovering with a 0.3 kg payload its controller does not know of: 3 s of 1 kHz
/// samples into the wrench estimator (r = 2, 20 rad/s) and eq. (27), both in the scalar S.
/// Returns the mass estimate in 1e-9 kg (no floating-point printing on the target), -1 if the
/// estimators refused their parameters; `timer` brackets each update of both estimators.
template <class S, class Timer>
long long estimate_hover_mass(Timer& timer) {
  namespace est = geoflight::estimation;
  const geoflight::model::QuadrotorParams vehicle = geoflight::model::ardrone();
  est::WrenchEstimatorParams wp;
  wp.mass_kg = vehicle.mass_kg;
  wp.inertia_kgm2 = vehicle.inertia_kgm2;
  wp.gravity_mps2 = vehicle.gravity_mps2;
  wp.order = 2;
  wp.cutoff_radps = 20.0;
  wp.nominal_dt_s = 1e-3;
  est::MassEstimatorParams mp;
  mp.nominal_mass_kg = vehicle.mass_kg;
  mp.gravity_mps2 = vehicle.gravity_mps2;
  geoflight::ParamError error;
  std::optional<est::WrenchEstimatorT<S>> made_wrench = est::WrenchEstimatorT<S>::create(wp, error);
  std::optional<est::MassEstimatorT<S>> made_mass = est::MassEstimatorT<S>::create(mp, error);
  if (!made_wrench || !made_mass) return -1;
  est::WrenchEstimatorT<S>& wrench = *made_wrench;
  est::MassEstimatorT<S>& mass = *made_mass;

  est::WrenchEstimatorInputT<S> in;  // at rest, level: v = 0, omega = 0, R = I
  in.thrust_N = static_cast<S>((vehicle.mass_kg + 0.3) * vehicle.gravity_mps2);
  const S dt_s = S(1e-3);
  for (int k = 0; k < 3000; ++k) {
    timer.start();
    wrench.update(in, dt_s);
    mass.update(wrench.force_world_N(), dt_s);
    timer.stop();
  }
  return static_cast<long long>(static_cast<double>(mass.mass_kg()) * 1e9 + 0.5);
}

}  // namespace units
