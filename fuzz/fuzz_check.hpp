// What the harnesses check of an error the readers throw: the readers promise a clear message
// (file, line, what is wrong), so an error that says less is a bug as much as a crash is.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "dyadic/io/matrix_market.hpp"
#include "dyadic/model/load_model.hpp"

namespace dyadic::fuzz {

/// Reports a broken promise and aborts, which libFuzzer records as a crash with its input.
[[noreturn]] inline void bug(std::string_view what, const std::exception& e) {
  std::fprintf(stderr, "==fuzz== %.*s: %s\n", static_cast<int>(what.size()), what.data(), e.what());
  std::abort();
}

/// A ModelError (model and scenario files): FILE:LINE: FIELD: MESSAGE on one line. An "internal
/// error" is how the loaders wrap an unexpected std::exception (yaml_fields.cpp): a bug.
inline void check(const model::ModelError& e) {
  const std::string_view what = e.what();
  if (e.file().empty() || e.line() < 1 || e.field().empty() || e.message().empty()) bug("incomplete error", e);
  if (what.find('\n') != std::string_view::npos) bug("error of more than one line", e);
  if (e.message().starts_with("internal error")) bug("unexpected exception inside the loader", e);
}

/// What model.hpp promises of a loaded model; input that breaks it must have been refused (a
/// huge axis whose norm overflows, a product that leaves the range of double, ...).
inline void check(const model::Model& m) {
  const auto finite = [](const ga::Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  const auto broken = [](const char* what) {
    std::fprintf(stderr, "==fuzz== loaded model breaks its invariants: %s\n", what);
    std::abort();
  };
  if (!finite(m.gravity)) broken("gravity not finite");
  for (size_t b = 1; b < m.bodies.size(); ++b)
    if (!(std::isfinite(m.bodies[b].mass) && m.bodies[b].mass > 0) || !finite(m.bodies[b].inertia))
      broken("body mass or inertia");
  for (const model::Dof& d : m.dofs) {
    if (!finite(d.axis) || !(std::abs(ga::norm(d.axis) - 1.0) <= 1e-9)) broken("dof axis not a unit vector");
    if (!(d.lower <= d.upper)) broken("dof bounds");
    for (double x : {d.friction, d.stiffness, d.rest, d.damping, d.coulomb})
      if (!std::isfinite(x)) broken("dof friction, spring or damper not finite");
  }
  for (const model::Hinge& h : m.hinges)
    for (const model::Link& l : h.links)
      if (!finite(l.offset) || !std::isfinite(l.fixed_rotation.a) || !finite(l.fixed_rotation.b) ||
          !(std::abs(ga::norm2(l.fixed_rotation) - 1.0) <= 1e-9))
        broken("link offset or fixed rotation");
  for (const model::Actuator& a : m.actuators) {
    if (!(a.lower <= a.upper)) broken("actuator limits");
    for (const auto& drive : a.drives)
      if (!std::isfinite(drive.coefficient)) broken("drive coefficient not finite");
  }
}

/// A FormatError (Matrix Market and vector files): the file named, a message. Line 0 is allowed
/// only for errors of the stream as a whole.
inline void check(const io::FormatError& e, const std::string& file) {
  if (e.file() != file || e.line() < 0 || e.message().empty()) bug("incomplete error", e);
}

}  // namespace dyadic::fuzz
