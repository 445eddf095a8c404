#include "bindings.hpp"

PYBIND11_MODULE(_geoflight, m) {
  m.doc() = "geoflight: SO(3) geometric control, momentum-based estimation and APF obstacle "
            "avoidance for quadrotors (NED world frame, FRD body frame, SI units).";
  geoflight::python::bind_state(m);
  geoflight::python::bind_core(m);
  geoflight::python::bind_world(m);
}
