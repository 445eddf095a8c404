#pragma once
// The parts of the extension module geoflight._geoflight, one per layer.

#include <pybind11/pybind11.h>

namespace geoflight::python {

/// An Eigen field as a property whose getter is a writable NumPy view into the object
/// (`state.p[2] = -1` writes the field; def_readwrite would give a read-only view) and whose
/// setter takes any array of the field's shape.
template <class Class, class C, class T>
void def_eigen(Class& cls, const char* name, T C::*member, const char* doc = "") {
  cls.def_property(
      name, [member](C& self) -> T& { return self.*member; }, [member](C& self, const T& v) { self.*member = v; },
      doc);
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
