// Compiled (not run) with the firmware flags and -Wdouble-promotion -Werror
// (core_headers_no_exceptions in tests/CMakeLists.txt): every single-precision template of the
// APF force laws and of the minimum-jerk evaluation is instantiated, so a double constant or a
// double function call in their per-call code fails the build.
#include "instantiation_source.hpp"
#include "geoflight/planning/apf.hpp"
#include "geoflight/trajectory/min_jerk.hpp"

namespace geoflight {
using OneObstacleSourceF = test::OneObstacleSourceT<float>;  // for total_force's instantiation

template struct planning::AttractiveLawT<float>;
template struct planning::RepulsiveLawT<float>;
template struct planning::ApfLawT<float>;
template struct planning::ObstacleInfluenceT<float>;
template class planning::RepulsionAccumulatorT<float>;
template struct planning::ApfForceT<float>;
template float planning::attractive_potential_quadratic<float>(const Eigen::Vector3f&, const Eigen::Vector3f&,
                                                                float) noexcept;
template float planning::attractive_potential_conic<float>(const Eigen::Vector3f&, const Eigen::Vector3f&,
                                                            float) noexcept;
template float planning::attractive_potential<float>(const Eigen::Vector3f&, const Eigen::Vector3f&,
                                                      const planning::AttractiveLawT<float>&) noexcept;
template Eigen::Vector3f planning::attractive_force<float>(const Eigen::Vector3f&, const Eigen::Vector3f&,
                                                           const planning::AttractiveLawT<float>&) noexcept;
template float planning::apf_ipow<float>(float, int) noexcept;
template float planning::repulsive_potential<float>(float, const planning::RepulsiveLawT<float>&) noexcept;
template float planning::repulsive_magnitude<float>(float, const planning::RepulsiveLawT<float>&, float) noexcept;
template Eigen::Vector3f planning::repulsive_force<float>(const Eigen::Vector3f&,
                                                          const planning::ObstacleInfluenceT<float>&, float) noexcept;
template planning::ApfForceF planning::total_force<float, const OneObstacleSourceF&>(
    const Eigen::Vector3f&, const Eigen::Vector3f&, const planning::ApfLawT<float>&,
    const OneObstacleSourceF&) noexcept;
template class trajectory::MinJerkTrajectoryT<float>;
}  // namespace geoflight
