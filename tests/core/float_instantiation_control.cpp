// Compiled (not run) with the firmware flags and -Wdouble-promotion -Werror
// (core_headers_no_exceptions in tests/CMakeLists.txt): every member of the single-precision
// controller chain is instantiated, so a double constant or a double function call in its
// per-cycle code fails the build.
#include "geoflight/control/desired_attitude.hpp"
#include "geoflight/control/geometric_controller.hpp"
#include "geoflight/math/so3.hpp"
#include "geoflight/model/allocation.hpp"
#include "geoflight/model/inertia.hpp"
#include "geoflight/state/flat_reference.hpp"
#include "geoflight/state/rigid_body_state.hpp"
#include "geoflight/state/wrench.hpp"

namespace geoflight {
template class control::GeometricControllerT<float>;
template class model::AllocatorT<float>;
template class model::InertiaT<float>;
template struct state::RigidBodyStateT<float>;
template struct state::FlatReferenceT<float>;
template struct state::WrenchT<float>;
template control::DesiredAttitudeT<float> control::desired_attitude<float>(
    const Eigen::Vector3f&, const Eigen::Vector3f&, const Eigen::Vector3f&, const control::HeadingT<float>&,
    const Eigen::Vector3f&) noexcept;
template Eigen::Matrix3f math::project_to_so3<float>(const Eigen::Matrix3f&, int) noexcept;
template float math::yaw_of<float>(const Eigen::Matrix3f&) noexcept;
}  // namespace geoflight
