#pragma once
// Methods bound straight to CPython's vectorcall convention (METH_FASTCALL | METH_KEYWORDS), for
// the calls a Python control loop makes at every step (state, update, allocate, step).
//
// Why: pybind11's dispatcher costs about 300 ns a call on the reference machine (the argument
// tuple, the bound-method object, the overload loop, its casters' type-map lookups), which made
// a controller + allocator + plant step from Python cost 3-6 us, most of it dispatch. A
// fast-call method descriptor costs about 50 ns a call (2026-12-17, 2-vCPU AMD EPYC VM).
//
// Arguments of bound types are read in place when their Python type is exactly the bound one;
// anything else (subclasses, conversions) goes through pybind11's own casters, so that what a
// pybind11 method accepts is still accepted. The docstring's first line is the signature in
// pybind11's format, so that help() and pybind11-stubgen read these methods like the others.

#include <pybind11/pybind11.h>

#include <array>
#include <cstddef>
#include <cstring>
#include <string>
#include <typeinfo>
#include <utility>

namespace geoflight::python::fastcall {

/// pybind11's record of the Python type bound to T (looked up once).
template <class T>
const pybind11::detail::type_info* type_of() {
  static const pybind11::detail::type_info* const ti = pybind11::detail::get_type_info(typeid(T), true);
  return ti;
}

/// The T inside `o`, or nullptr when `o` is not exactly T's bound type or holds no value yet.
template <class T>
T* exact(PyObject* o) {
  const auto* ti = type_of<T>();
  if (Py_TYPE(o) != ti->type) return nullptr;
  auto* inst = reinterpret_cast<pybind11::detail::instance*>(o);
  if (!inst->simple_layout) return nullptr;
  return static_cast<T*>(inst->simple_value_holder[0]);
}

/// The T inside `o` (in place for exactly T, else pybind11's caster), or TypeError naming the
/// method, the parameter and what was expected.
template <class T>
T& arg(PyObject* o, const char* method, const char* param, const char* expected) {
  if (T* p = exact<T>(o)) return *p;
  try {
    return pybind11::handle(o).cast<T&>();
  } catch (const pybind11::cast_error&) {
    throw pybind11::type_error(std::string(method) + "(): " + param + ": expected " + expected + ", got " +
                               Py_TYPE(o)->tp_name);
  }
}

/// A new Python object holding a copy of `v` (its bound type).
template <class T>
PyObject* result(T&& v) {
  return pybind11::cast(std::forward<T>(v), pybind11::return_value_policy::move).release().ptr();
}

/// A Python object holding a copy of `v`, recycled when possible: up to two results of each type
/// are kept, and one that nothing else refers to any more (reference count 1, no weak reference,
/// no NumPy view, which holds a reference) is refilled and returned instead of a new object. A
/// loop that rebinds its variable each step (`x = sim.state()`) so gets the same two objects back
/// and pays no allocation and no pybind11 instance registration (about 350 ns a result here);
/// the reuse cannot be observed, since no one else holds the object. The GIL guards the slots:
/// every fast-call method runs holding it.
template <class T>
PyObject* recycled(const T& v) {
  static std::array<PyObject*, 2> slot{};  // never released: they live as long as the module
  static std::size_t next = 0;
  for (PyObject* o : slot) {
    if (!o || Py_REFCNT(o) != 1) continue;
    auto* inst = reinterpret_cast<pybind11::detail::instance*>(o);
    if (inst->weakrefs) continue;
    *static_cast<T*>(inst->simple_value_holder[0]) = v;
    Py_INCREF(o);
    return o;
  }
  PyObject* fresh = result(T(v));
  Py_INCREF(fresh);
  // The slots are consistent before the old object may go: its deallocation can run Python code
  // (a weak reference's callback), and so another thread's call.
  PyObject* old = slot[next];
  slot[next] = fresh;
  next = 1 - next;
  Py_XDECREF(old);
  return fresh;
}

/// The arguments of one call, by parameter: positional first, then keywords; nullptr where a
/// parameter was not given. TypeError, worded as CPython does, for too many positional
/// arguments, an unknown or repeated keyword, or a missing required parameter.
template <std::size_t N>
std::array<PyObject*, N> parse(const char* method, const std::array<const char*, N>& names, std::size_t required,
                               PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) {
  std::array<PyObject*, N> a{};
  const auto npos = static_cast<std::size_t>(nargs);
  if (npos > N)
    throw pybind11::type_error(std::string(method) + "() takes " + std::to_string(N) + " positional argument" +
                               (N == 1 ? "" : "s") + " but " + std::to_string(npos) + " were given");
  for (std::size_t i = 0; i < npos; ++i) a[i] = args[i];
  const Py_ssize_t nkw = kwnames ? PyTuple_GET_SIZE(kwnames) : 0;
  for (Py_ssize_t k = 0; k < nkw; ++k) {
    const char* key = PyUnicode_AsUTF8(PyTuple_GET_ITEM(kwnames, k));
    if (!key) throw pybind11::error_already_set();
    std::size_t i = 0;
    while (i < N && std::strcmp(key, names[i]) != 0) ++i;
    if (i == N)
      throw pybind11::type_error(std::string(method) + "() got an unexpected keyword argument '" + key + "'");
    if (a[i])
      throw pybind11::type_error(std::string(method) + "() got multiple values for argument '" + key + "'");
    a[i] = args[nargs + k];
  }
  for (std::size_t i = 0; i < required; ++i)
    if (!a[i])
      throw pybind11::type_error(std::string(method) + "() missing required argument '" + names[i] + "'");
  return a;
}

/// Runs `body`, turning a C++ exception into the Python one pybind11 would raise.
template <class F>
PyObject* guarded(F&& body) noexcept {
  try {
    return body();
  } catch (pybind11::error_already_set& e) {
    e.restore();
  } catch (const pybind11::builtin_exception& e) {
    e.set_error();
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
  } catch (...) {
    PyErr_SetString(PyExc_RuntimeError, "unknown C++ exception");
  }
  return nullptr;
}

/// The method `name` of `cls`, taking the parameters `names` (the first `required` of them
/// required) and calling `body(self, args)` with the parsed arguments (nullptr where omitted);
/// `body` returns a new reference. `Tag` makes each method's static record distinct.
template <class Tag, class Self, std::size_t N>
struct Method {
  using Body = PyObject* (*)(Self&, const std::array<PyObject*, N>&);
  static inline const char* name = nullptr;
  static inline std::array<const char*, N> names{};
  static inline std::size_t required = 0;
  static inline Body body = nullptr;
  static inline PyMethodDef def{};

  static PyObject* call(PyObject* self, PyObject* const* args, Py_ssize_t nargs, PyObject* kwnames) noexcept {
    return guarded([&]() -> PyObject* {
      Self* s = exact<Self>(self);
      if (!s) s = &pybind11::handle(self).cast<Self&>();
      return body(*s, parse(name, names, required, args, nargs, kwnames));
    });
  }
};

/// Installs Method<Tag, Self, N> as `cls.<name>` with the docstring `doc` (its first line the
/// pybind11-style signature).
template <class Tag, class Self, std::size_t N, class Class>
void def(Class& cls, const char* name, const std::array<const char*, N>& names, std::size_t required,
         typename Method<Tag, Self, N>::Body body, const char* doc) {
  using M = Method<Tag, Self, N>;
  M::name = name;
  M::names = names;
  M::required = required;
  M::body = body;
  M::def = PyMethodDef{name, reinterpret_cast<PyCFunction>(reinterpret_cast<void (*)()>(&M::call)),
                       METH_FASTCALL | METH_KEYWORDS, doc};
  PyObject* descr = PyDescr_NewMethod(reinterpret_cast<PyTypeObject*>(cls.ptr()), &M::def);
  if (!descr) throw pybind11::error_already_set();
  cls.attr(name) = pybind11::reinterpret_steal<pybind11::object>(descr);
}

}  // namespace geoflight::python::fastcall
