#pragma once
// A geometry source of the shape the planners take (one obstacle, reported through a
// RepulsionAccumulatorT), for the explicit instantiations of their member templates in
// float_instantiation_*.cpp and double_instantiation_core.cpp.
#include <Eigen/Core>

#include "geoflight/planning/apf.hpp"

namespace geoflight::test {

template <class S>
struct OneObstacleSourceT {
  planning::ObstacleInfluenceT<S> obstacle;
  void operator()(const Eigen::Matrix<S, 3, 1>&, planning::RepulsionAccumulatorT<S>& acc) const noexcept {
    acc.add(obstacle);
  }
};

}  // namespace geoflight::test
