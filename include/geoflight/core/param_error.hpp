#pragma once
// Errors without exceptions: what a parameter check found, as static text, so that a flight
// build with -fno-exceptions can check its configuration and report why it was refused.
//
// The convention, in every core folder (docs/linking_core.md, "Errors without exceptions"):
//  - each parameter struct has `ParamError check() const noexcept` (empty when valid);
//  - each class that needs valid parameters has `static ParamError check(args) noexcept` and
//    `static std::optional<T> create(args, ParamError& error)`: no object unless the check
//    passed, so the per-cycle functions never see invalid parameters;
//  - where exceptions exist (GEOFLIGHT_HAS_EXCEPTIONS), the throwing `validate()` and the
//    throwing constructors remain: std::invalid_argument(describe(error)).

#if !defined(GEOFLIGHT_HAS_EXCEPTIONS)
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS) || defined(_CPPUNWIND)
#define GEOFLIGHT_HAS_EXCEPTIONS 1
#else
#define GEOFLIGHT_HAS_EXCEPTIONS 0
#endif
#endif

#if GEOFLIGHT_HAS_EXCEPTIONS
#include <stdexcept>
#include <string>
#endif

namespace geoflight {

/// Static strings only (no heap): `where` names the struct the field belongs to ("vehicle",
/// "controller", "AttractiveParams"), `field` is spelled as in that struct ("mass_kg",
/// "gains.K_p", "rotors[2].c_T"), and `message` is what was expected, read after the field
/// ("must be finite and > 0"). Empty (false) when the check passed.
struct ParamError {
  const char* where = nullptr;
  const char* field = nullptr;
  const char* message = nullptr;
  constexpr explicit operator bool() const noexcept { return field != nullptr; }
};

/// Tag of the constructors that skip the check: for create() and for a class whose own
/// check() has already covered a member's parameters. The caller vouches that they pass.
struct Unchecked {};
inline constexpr Unchecked unchecked{};

#if GEOFLIGHT_HAS_EXCEPTIONS
/// "<where>: <field> <message>", e.g. "vehicle: mass_kg must be a positive number".
inline std::string describe(const ParamError& e) {
  return e ? std::string(e.where) + ": " + e.field + " " + e.message : std::string();
}

/// Throws std::invalid_argument(describe(e)) if `e` is an error; otherwise returns the tag, so
/// that a throwing constructor can delegate: `T(p) : T(throw_if_error(check(p)), p) {}`.
inline Unchecked throw_if_error(const ParamError& e) {
  if (e) throw std::invalid_argument(describe(e));
  return unchecked;
}
#endif

}  // namespace geoflight
