#pragma once
// The shipped scenarios that fly without a map: the obstacle-free ones and the offline APF
// missions (apf_offline and apf_dynamic), for value-parameterised tests over all of them. The
// turbulence pairs and ground_effect.yaml fly their whole duration on purpose (their RMS is
// taken over it) and are flown by test_aerodynamics_flights.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace geoflight::test {

inline auto mapless_shipped_scenarios() {
  return ::testing::Values("free_flight.yaml", "disturbance_rejection.yaml", "mass_estimation.yaml",
                           "gazebo_offline.yaml", "simulink_offline.yaml", "dynamic_apf.yaml",
                           "gazebo_offline_gusty.yaml");
}

/// "free_flight.yaml" -> "freeflight": a GoogleTest name.
inline std::string scenario_test_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string name = info.param;
  name = name.substr(0, name.find('.'));
  name.erase(std::remove(name.begin(), name.end(), '_'), name.end());
  return name;
}

}  // namespace geoflight::test
