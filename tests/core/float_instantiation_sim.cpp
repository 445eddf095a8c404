// The single-precision plant instantiated with the firmware flags and -Wdouble-promotion
// -Werror (core_headers_no_exceptions in tests/CMakeLists.txt): the whole class, and its
// templated steps with each disturbance the library ships, so that a double constant or a
// double function call in the per-step code fails the build.
#include "geoflight/sim/aerodynamics.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/rigid_body_state.hpp"

namespace geoflight {
template struct state::ExternalWrenchT<float>;
template struct sim::ConstantWrenchT<float>;
template class sim::DisturbancesT<float>;
template class sim::QuadrotorSimT<float>;
template sim::DisturbancesF sim::Disturbances::cast<float>() const noexcept;

template void sim::QuadrotorSimF::step<sim::ConstantWrenchF>(const model::RotorVectorT<float>&,
                                                             const sim::ConstantWrenchF&) noexcept;
template void sim::QuadrotorSimF::step<sim::DisturbancesF>(const model::RotorVectorT<float>&,
                                                           const sim::DisturbancesF&) noexcept;
template void sim::QuadrotorSimF::step_wrench<sim::ConstantWrenchF>(const state::WrenchF&,
                                                                    const sim::ConstantWrenchF&) noexcept;
template void sim::QuadrotorSimF::step_wrench<sim::DisturbancesF>(const state::WrenchF&,
                                                                  const sim::DisturbancesF&) noexcept;
}  // namespace geoflight

namespace geoflight {
template class sim::WindFieldT<float>;
template class sim::AerodynamicsT<float>;
template float sim::ground_effect_ratio<float>(float, float, float) noexcept;
}  // namespace geoflight
