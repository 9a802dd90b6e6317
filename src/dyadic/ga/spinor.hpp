// Unitary spinors R = a + i b of E3 (2.62)-(2.70), the rotations of the kinematics.
//
// Conventions (docs/notation.md):
//  * R maps body coordinates to world coordinates: r = R^dagger r' R (rotate(R, r')).
//  * Product (2.70): R1 R2 = a1 a2 - b1.b2 + i (a1 b2 + a2 b1 - b1 x b2); applying R1 first and then
//    R2 is the spinor R1 R2, so Mat(R1 R2) = Mat(R2) Mat(R1).
//  * Mat(R) (2.110) equals the standard (Hamilton) matrix of the quaternion q = (a, b);
//    R = cos(phi/2) + i sin(phi/2) n is the rotation by +phi about n (right hand).
//  * World angular velocity omega: dR/dt = 1/2 R i omega = 1/2 Rbar omega (the 4x4 column form
//    [a; b] of spinors, Rbar the 4x3 matrix of docs/notation.md; the OCR of (2.112) is garbled).
//  * R and -R are the same rotation (double cover): compare rotations with same_rotation().
#pragma once

#include <array>
#include <cmath>

#include "dyadic/ga/vec3.hpp"

namespace dyadic::ga {

struct Spinor {
  double a = 1.0;  ///< scalar part
  Vec3 b;          ///< bivector part i b, stored as the vector b
};

/// Spinor product (2.70).
constexpr Spinor operator*(const Spinor& r1, const Spinor& r2) {
  return {r1.a * r2.a - dot(r1.b, r2.b), r1.a * r2.b + r2.a * r1.b - cross(r1.b, r2.b)};
}
constexpr Spinor operator+(const Spinor& r1, const Spinor& r2) { return {r1.a + r2.a, r1.b + r2.b}; }
constexpr Spinor operator-(const Spinor& r1, const Spinor& r2) { return {r1.a - r2.a, r1.b - r2.b}; }
constexpr Spinor operator-(const Spinor& r) { return {-r.a, -r.b}; }
constexpr Spinor operator*(double s, const Spinor& r) { return {s * r.a, s * r.b}; }

/// Reverse R^dagger = a - i b ((2.15), (2.41)); the inverse of a unitary spinor (2.61).
constexpr Spinor reverse(const Spinor& r) { return {r.a, -r.b}; }
/// |R|^2 = R^dagger R = a^2 + b.b.
constexpr double norm2(const Spinor& r) { return r.a * r.a + dot(r.b, r.b); }
/// 4-component inner product (a1 a2 + b1.b2): positive iff R2 is the closer of +-R2 to R1.
constexpr double dot4(const Spinor& r1, const Spinor& r2) { return r1.a * r2.a + dot(r1.b, r2.b); }

inline Spinor normalized(const Spinor& r) {
  const double s = 1.0 / std::sqrt(norm2(r));
  return {s * r.a, s * r.b};
}

/// The rotation by the angle `phi` about the unit vector `axis` (for building models and tests;
/// the kinematics itself never calls a trigonometric function).
inline Spinor from_axis_angle(const Vec3& axis, double phi) {
  return {std::cos(0.5 * phi), std::sin(0.5 * phi) * axis};
}

/// r = R^dagger r' R: body coordinates r' to world coordinates (2.64), evaluated as
/// r' + 2a (b x r') + 2 b x (b x r') (unit R).
constexpr Vec3 rotate(const Spinor& r, const Vec3& v) {
  const Vec3 t = cross(r.b, v);
  return v + 2.0 * r.a * t + 2.0 * cross(r.b, t);
}
/// r' = R r R^dagger: world to body coordinates (the inverse of rotate).
constexpr Vec3 rotate_inverse(const Spinor& r, const Vec3& v) {
  const Vec3 t = cross(r.b, v);
  return v - 2.0 * r.a * t + 2.0 * cross(r.b, t);
}

/// R i w as a spinor: -b.w + i (a w - b x w). This is Rbar w; dR/dt = 1/2 R i omega.
constexpr Spinor times_i(const Spinor& r, const Vec3& w) { return {-dot(r.b, w), r.a * w - cross(r.b, w)}; }

/// Column k (0..2) of Rbar, i.e. R i e_k.
constexpr Spinor rbar_column(const Spinor& r, int k) { return times_i(r, unit(k)); }

/// The 4x4 product matrix [R1 | R1bar] of (2.113): column form of R1 R2 = [R1 | R1bar] [a2; b2].
/// Row-major, rows/columns ordered (a, b1, b2, b3).
constexpr std::array<std::array<double, 4>, 4> product_matrix(const Spinor& r1) {
  const double a = r1.a, b1 = r1.b.x, b2 = r1.b.y, b3 = r1.b.z;
  return {{{a, -b1, -b2, -b3}, {b1, a, b3, -b2}, {b2, -b3, a, b1}, {b3, b2, -b1, a}}};
}

/// Mat(R) (2.110): rotate(R, v) = Mat(R) v. Row-major.
constexpr std::array<std::array<double, 3>, 3> matrix(const Spinor& r) {
  const double a = r.a, x = r.b.x, y = r.b.y, z = r.b.z;
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - a * z), 2 * (x * z + a * y)},
           {2 * (x * y + a * z), 1 - 2 * (x * x + z * z), 2 * (y * z - a * x)},
           {2 * (x * z - a * y), 2 * (y * z + a * x), 1 - 2 * (x * x + y * y)}}};
}

/// Spinor update (3.47) after a world-frame rotation increment d (Remark 3.5):
/// R (1 + 1/2 i d) / sqrt(1 + |d|^2 / 4).
inline Spinor update(const Spinor& r, const Vec3& d) {
  const Spinor t = r + 0.5 * times_i(r, d);
  return (1.0 / std::sqrt(1.0 + 0.25 * dot(d, d))) * t;
}

/// Whether R1 and R2 are the same rotation within tol (R and -R are).
inline bool same_rotation(const Spinor& r1, const Spinor& r2, double tol) {
  const double s = dot4(r1, r2) >= 0 ? 1.0 : -1.0;
  const Spinor d = r1 - s * r2;
  return std::sqrt(norm2(d)) <= tol;
}

}  // namespace dyadic::ga
