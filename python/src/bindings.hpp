#pragma once
// The parts of the extension module geoflight._geoflight, one per layer.

#include <pybind11/pybind11.h>

#include "geoflight/core/param_error.hpp"

namespace geoflight::python {

/// An Eigen field as a property whose getter is a writable NumPy view into the object
/// (`state.p[2] = -1` writes the field; def_readwrite would give a read-only view) and whose
/// setter takes any array of the field's shape. `extra`: the docstring and other attributes.
template <class Class, class C, class T, class... Extra>
void def_eigen(Class& cls, const char* name, T C::*member, const Extra&... extra) {
  cls.def_property(
      name, [member](C& self) -> T& { return self.*member; }, [member](C& self, const T& v) { self.*member = v; },
      extra...);
}

/// copy.copy and copy.deepcopy of a bound value type.
template <class T>
void copyable(pybind11::class_<T>& c) {
  c.def("__copy__", [](const T& self) { return T(self); });
  c.def("__deepcopy__", [](const T& self, pybind11::dict) { return T(self); }, pybind11::arg("memo"));
}

/// A parameter check's result for Python: None when it passed, else "<where>: <field> <message>".
inline pybind11::object check_result(const ParamError& e) {
  return e ? pybind11::object(pybind11::str(describe(e))) : pybind11::object(pybind11::none());
}

/// State types and vehicle parameters (shared by both layers): RigidBodyState, FlatReference,
/// Wrench, ExternalWrench, Rotor, QuadrotorParams.
void bind_state(pybind11::module_& m);
/// The core's per-step classes: allocator, controller, plant, estimators, trajectory, APF laws.
void bind_core(pybind11::module_& m);
/// Part of bind_core: the wrench and mass estimators and the Butterworth tuning (eqs. 23-27).
void bind_estimation(pybind11::module_& m);
/// Part of bind_core: the minimum-jerk trajectory and the APF force laws (eqs. 14-22).
void bind_planning(pybind11::module_& m);
/// Scenarios, flights and their results; ScenarioError.
void bind_world(pybind11::module_& m);

}  // namespace geoflight::python
