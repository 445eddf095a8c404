// Every member of the estimators instantiated for float (and double), so that the whole
// class, not only what a test happens to call, compiles as firmware builds it:
//   -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Wdouble-promotion -Werror.
// -Wdouble-promotion catches any float -> double promotion left in the per-step code.
#include "geoflight/estimation/butterworth.hpp"
#include "geoflight/estimation/mass_estimator.hpp"
#include "geoflight/estimation/wrench_estimator.hpp"

template struct geoflight::estimation::WrenchEstimatorInputT<float>;
template class geoflight::estimation::WrenchEstimatorT<float>;
template class geoflight::estimation::MassEstimatorT<float>;

template struct geoflight::estimation::WrenchEstimatorInputT<double>;
template class geoflight::estimation::WrenchEstimatorT<double>;
template class geoflight::estimation::MassEstimatorT<double>;

