// Compiled (not run) with the firmware flags (core_headers_no_exceptions in
// tests/CMakeLists.txt): the double instantiation of every class template of the core, as a
// double flight computer built without exceptions or RTTI would compile it. Only the
// no-throw paths exist there (create(), the Unchecked constructors), so a member that throws
// outside `#if GEOFLIGHT_HAS_EXCEPTIONS` fails the build. The float instantiations are in
// float_instantiation_*.cpp.
#include "instantiation_source.hpp"
#include "geoflight/control/desired_attitude.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/inertia.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/force_filter.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/planning/reference_shaper.hpp"
#include "geoflight/planning/stuck_monitor.hpp"
#include "geoflight/sim/disturbance.hpp"
#include "geoflight/sim/quadrotor_sim.hpp"
#include "geoflight/state/flat_reference.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/wrench.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace geoflight {
using OneObstacleSource = test::OneObstacleSourceT<double>;

template class control::GeometricControllerT<double>;
template struct control::ControllerOutputT<double>;
template class model::AllocatorT<double>;
template class model::InertiaT<double>;
template struct state::RigidBodyStateT<double>;
template struct state::FlatReferenceT<double>;
template struct state::WrenchT<double>;
template struct state::ExternalWrenchT<double>;
template class estimation::WrenchEstimatorT<double>;
template class estimation::MassEstimatorT<double>;
template struct sim::ConstantWrenchT<double>;
template class sim::DisturbancesT<double>;
template class sim::QuadrotorSimT<double>;
template void sim::QuadrotorSim::step<sim::Disturbances>(const model::RotorVector&, const sim::Disturbances&) noexcept;
template void sim::QuadrotorSim::step_wrench<sim::Disturbances>(const state::Wrench&, const sim::Disturbances&) noexcept;
template class trajectory::MinJerkTrajectoryT<double>;
template struct planning::AttractiveLawT<double>;
template struct planning::RepulsiveLawT<double>;
template struct planning::ApfLawT<double>;
template struct planning::ObstacleInfluenceT<double>;
template class planning::RepulsionAccumulatorT<double>;
template struct planning::ApfForceT<double>;
template planning::ApfForce planning::total_force<double, const OneObstacleSource&>(
    const Eigen::Vector3d&, const Eigen::Vector3d&, const planning::ApfLaw&, const OneObstacleSource&) noexcept;
template class planning::ForceFilterT<double>;
template struct planning::AlphaLawT<double>;
template class planning::ReferenceShaperT<double>;
template struct planning::ShapedReferenceT<double>;
template class planning::StuckMonitorT<double>;
template class planning::LocalMinimumEscapeCoreT<double>;
template class planning::LocalMinimumEscapeT<double, const OneObstacleSource>;
template class planning::DynamicApfT<double>;
template struct planning::DesiredStateT<double>;
}  // namespace geoflight
