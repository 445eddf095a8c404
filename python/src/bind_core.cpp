// The core's per-step classes.

#include "bindings.hpp"

namespace geoflight::python {
namespace py = pybind11;

void bind_core(py::module_& /*m*/) {}

}  // namespace geoflight::python
