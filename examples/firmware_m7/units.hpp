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
inline constexpr std::size_t kMassEstimatorBytes = sizeof(geoflight::estimation::MassEstimator);

/// The ArDrone hovering with a 0.3 kg payload its controller does not know of: 2 s of 1 kHz
/// samples into the wrench estimator (r = 2, 20 rad/s) and eq. (27). Returns the mass
/// estimate in 1e-9 kg (no floating-point printing on the target), -1 if the estimators
/// refused their parameters; `timer` brackets each update of both estimators.
template <class Timer>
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
  std::optional<est::WrenchEstimator> made_wrench = est::WrenchEstimator::create(wp, error);
  std::optional<est::MassEstimator> made_mass = est::MassEstimator::create(mp, error);
  if (!made_wrench || !made_mass) return -1;
  est::WrenchEstimator& wrench = *made_wrench;
  est::MassEstimator& mass = *made_mass;

  est::WrenchEstimatorInput in;  // at rest, level: v = 0, omega = 0, R = I
  in.thrust_N = (vehicle.mass_kg + 0.3) * vehicle.gravity_mps2;
  for (int k = 0; k < 2000; ++k) {
    timer.start();
    wrench.update(in, 1e-3);
    mass.update(wrench.force_world_N(), 1e-3);
    timer.stop();
  }
  return static_cast<long long>(mass.mass_kg() * 1e9 + 0.5);
}

}  // namespace units
