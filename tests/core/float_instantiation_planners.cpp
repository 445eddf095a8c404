// Compiled (not run) with the firmware flags and -Wdouble-promotion -Werror
// (core_headers_no_exceptions in tests/CMakeLists.txt): every single-precision template of the
// online planning chain (force filter, reference shaper, stuck monitor, local-minimum escape,
// dynamic APF) is instantiated, so a double constant or a double function call in their
// per-cycle code fails the build. Member templates on a source are instantiated through a
// float source of the shape a float geometry source has.
#include "instantiation_source.hpp"
#include "geoflight/planning/apf_planner.hpp"
#include "geoflight/planning/force_filter.hpp"
#include "geoflight/planning/local_minimum.hpp"
#include "geoflight/planning/reference_shaper.hpp"
#include "geoflight/planning/stuck_monitor.hpp"

namespace geoflight {
using OneObstacleSourceF = test::OneObstacleSourceT<float>;

template struct planning::AlphaLawT<float>;
template class planning::ForceFilterT<float>;
template struct planning::ShapedReferenceT<float>;
template class planning::ReferenceShaperT<float>;
template class planning::StuckMonitorT<float>;
template class planning::LocalMinimumEscapeCoreT<float>;
template void planning::LocalMinimumEscapeCoreT<float>::update_probing<const OneObstacleSourceF&>(
    float, const Eigen::Vector3f&, const Eigen::Vector3f&, const Eigen::Vector3f&, const Eigen::Vector3f&,
    const OneObstacleSourceF&, float) noexcept;
template class planning::LocalMinimumEscapeT<float, const OneObstacleSourceF>;
template struct planning::DesiredStateT<float>;
template class planning::DynamicApfT<float>;
template const planning::DesiredStateF& planning::DynamicApfT<float>::step<const OneObstacleSourceF&>(
    const Eigen::Vector3f&, float, const OneObstacleSourceF&, float, const Eigen::Vector3f*) noexcept;
template const planning::DesiredStateF&
planning::DynamicApfT<float>::step<planning::LocalMinimumEscapeF<const OneObstacleSourceF>&>(
    const Eigen::Vector3f&, float, planning::LocalMinimumEscapeF<const OneObstacleSourceF>&, float,
    const Eigen::Vector3f*) noexcept;
template bool planning::detail::remove_inward<float>(Eigen::Vector3f&, const Eigen::Vector3f&) noexcept;
template bool planning::detail::keep_above_ground<float>(Eigen::Vector3f&, const Eigen::Vector3f&, float,
                                                         bool&) noexcept;
}  // namespace geoflight
