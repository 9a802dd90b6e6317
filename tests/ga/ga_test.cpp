// Numerical verification of the geometric-algebra kernel (src/dyadic/ga) and of its conventions
// (docs/notation.md) against
//  * an independent implementation of the full algebra G3 (namespace g3 below), whose geometric
//    product is derived from nothing but the axioms e_k e_k = 1, e_j e_k = -e_k e_j (2.37);
//  * an independent Hamilton quaternion algebra (i^2 = j^2 = k^2 = ijk = -1);
//  * central finite differences for every time derivative.
// Equation numbers refer to the thesis (chapter 2, Appendix C/D, (3.47)).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "dyadic/ga/displacement.hpp"
#include "dyadic/ga/spinor.hpp"
#include "dyadic/ga/vec3.hpp"

namespace {

namespace ga = dyadic::ga;
using Mat3 = std::array<std::array<double, 3>, 3>;

// ------------------------------------------------------------------------------------------------
// Reference G3. Basis (in this order): 1, e1, e2, e3, e12, e23, e31, e123. Each basis element is a
// word of generators; the product of two basis elements concatenates their words and reduces the
// result with the two axioms only (adjacent distinct generators anticommute, equal ones cancel).
// ------------------------------------------------------------------------------------------------
namespace g3 {

enum Blade { S = 0, E1, E2, E3, E12, E23, E31, E123 };
const std::array<std::vector<int>, 8> kWords = {{{}, {1}, {2}, {3}, {1, 2}, {2, 3}, {3, 1}, {1, 2, 3}}};

struct Reduced {
  int mask;     // set of generators left (bit g-1 for e_g), in increasing order
  double sign;  // word = sign * (sorted product of the generators in mask)
};

// Bubble-sort the word; every exchange of two adjacent distinct generators flips the sign
// (e_j e_k = -e_k e_j), every adjacent equal pair is removed (e_k e_k = 1).
Reduced reduce(std::vector<int> w) {
  double sign = 1.0;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k + 1 < w.size(); ++k) {
      if (w[k] == w[k + 1]) {
        w.erase(w.begin() + static_cast<std::ptrdiff_t>(k), w.begin() + static_cast<std::ptrdiff_t>(k + 2));
        changed = true;
        break;
      }
      if (w[k] > w[k + 1]) {
        std::swap(w[k], w[k + 1]);
        sign = -sign;
        changed = true;
      }
    }
  }
  int mask = 0;
  for (int g : w) mask |= 1 << (g - 1);
  return {mask, sign};
}

struct Term {
  int blade;
  double sign;
};

// Express a reduced word in the basis above: basis element l has reduce(kWords[l]) = (mask_l, s_l),
// so (mask, s) = s * s_l * basis_l.
Term to_basis(const Reduced& r) {
  for (int l = 0; l < 8; ++l) {
    const Reduced b = reduce(kWords[l]);
    if (b.mask == r.mask) return {l, r.sign * b.sign};
  }
  return {-1, 0.0};  // unreachable: the 8 words cover all 8 generator sets
}

const std::array<std::array<Term, 8>, 8>& product_table() {
  static const auto table = [] {
    std::array<std::array<Term, 8>, 8> t{};
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 8; ++k) {
        std::vector<int> w = kWords[j];
        w.insert(w.end(), kWords[k].begin(), kWords[k].end());
        t[j][k] = to_basis(reduce(w));
      }
    return t;
  }();
  return table;
}

int grade(int blade) { return static_cast<int>(kWords[blade].size()); }

struct MV {
  std::array<double, 8> c{};
};

MV operator*(const MV& x, const MV& y) {
  MV r;
  const auto& t = product_table();
  for (int j = 0; j < 8; ++j)
    for (int k = 0; k < 8; ++k) r.c[t[j][k].blade] += t[j][k].sign * x.c[j] * y.c[k];
  return r;
}
MV operator+(const MV& x, const MV& y) {
  MV r;
  for (int k = 0; k < 8; ++k) r.c[k] = x.c[k] + y.c[k];
  return r;
}
MV operator-(const MV& x, const MV& y) {
  MV r;
  for (int k = 0; k < 8; ++k) r.c[k] = x.c[k] - y.c[k];
  return r;
}
MV operator*(double s, const MV& x) {
  MV r;
  for (int k = 0; k < 8; ++k) r.c[k] = s * x.c[k];
  return r;
}

/// Reversion: reverse the word of every basis element and reduce it again ((2.14), (2.15)).
MV rev(const MV& x) {
  MV r;
  for (int k = 0; k < 8; ++k) {
    std::vector<int> w(kWords[k].rbegin(), kWords[k].rend());
    const Term t = to_basis(reduce(w));
    r.c[t.blade] += t.sign * x.c[k];
  }
  return r;
}

MV part(const MV& x, int g) {
  MV r;
  for (int k = 0; k < 8; ++k)
    if (grade(k) == g) r.c[k] = x.c[k];
  return r;
}

MV scalar(double s) {
  MV r;
  r.c[S] = s;
  return r;
}
MV vec(const ga::Vec3& v) {
  MV r;
  r.c[E1] = v.x, r.c[E2] = v.y, r.c[E3] = v.z;
  return r;
}
ga::Vec3 vec_part(const MV& x) { return {x.c[E1], x.c[E2], x.c[E3]}; }

/// The dextral unit pseudoscalar i = e1 e2 e3 (2.38), computed as a product.
MV I() { return vec(ga::unit(0)) * vec(ga::unit(1)) * vec(ga::unit(2)); }

/// The spinor a + i b as a multivector (i b computed as a G3 product, not by a hand mapping).
MV mv(const ga::Spinor& r) { return scalar(r.a) + I() * vec(r.b); }

double max_abs(const MV& x) {
  double m = 0;
  for (double v : x.c) m = std::max(m, std::abs(v));
  return m;
}

}  // namespace g3

// ------------------------------------------------------------------------------------------------
// Independent Hamilton quaternions: q = w + x i + y j + z k with i^2 = j^2 = k^2 = ijk = -1.
// ------------------------------------------------------------------------------------------------
struct Quat {
  double w, x, y, z;
};
Quat hamilton(const Quat& p, const Quat& q) {
  return {p.w * q.w - p.x * q.x - p.y * q.y - p.z * q.z, p.w * q.x + p.x * q.w + p.y * q.z - p.z * q.y,
          p.w * q.y - p.x * q.z + p.y * q.w + p.z * q.x, p.w * q.z + p.x * q.y - p.y * q.x + p.z * q.w};
}
Quat conj(const Quat& q) { return {q.w, -q.x, -q.y, -q.z}; }
Quat quat(const ga::Spinor& r) { return {r.a, r.b.x, r.b.y, r.b.z}; }
/// The standard rotation matrix of a unit quaternion: column k is the vector part of q e_k q*.
Mat3 hamilton_matrix(const Quat& q) {
  Mat3 m{};
  for (int k = 0; k < 3; ++k) {
    const ga::Vec3 e = ga::unit(k);
    const Quat v = hamilton(hamilton(q, {0, e.x, e.y, e.z}), conj(q));
    m[0][k] = v.x, m[1][k] = v.y, m[2][k] = v.z;
  }
  return m;
}

// ------------------------------------------------------------------------------------------------
// Helpers.
// ------------------------------------------------------------------------------------------------
ga::Vec3 random_vec(std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> n(0.0, scale);
  return {n(rng), n(rng), n(rng)};
}
ga::Spinor random_spinor(std::mt19937_64& rng) {  // uniform on the unit 3-sphere
  std::normal_distribution<double> n(0.0, 1.0);
  return ga::normalized({n(rng), {n(rng), n(rng), n(rng)}});
}
g3::MV random_mv(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  g3::MV x;
  for (double& v : x.c) v = n(rng);
  return x;
}
ga::Vec3 unit_vec(const ga::Vec3& v) { return (1.0 / ga::norm(v)) * v; }

double dist(const ga::Vec3& p, const ga::Vec3& q) { return ga::norm(p - q); }
double dist(const ga::Spinor& p, const ga::Spinor& q) { return std::sqrt(ga::norm2(p - q)); }
double dist(const Mat3& p, const Mat3& q) {
  double m = 0;
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(p[j][k] - q[j][k]));
  return m;
}

Mat3 mul(const Mat3& p, const Mat3& q) {
  Mat3 m{};
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) m[j][k] += p[j][l] * q[l][k];
  return m;
}
ga::Vec3 mul(const Mat3& m, const ga::Vec3& v) {
  return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z, m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
          m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
}

std::array<double, 4> col(const ga::Spinor& r) { return {r.a, r.b.x, r.b.y, r.b.z}; }

constexpr double kTol = 1e-13;  // round-off tolerance for O(1) quantities
constexpr double kFdTol = 1e-8;  // central differences, h = 1e-5
constexpr double kH = 1e-5;

// ================================================================================================
// 1. The kernel against the reference G3: (2.41)-(2.47), (2.70), rotate, times_i.
// ================================================================================================

// The reference itself must satisfy the axioms before it can serve as a reference.
TEST(G3Reference, SatisfiesTheAxioms) {
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) {
      const g3::MV ej = g3::vec(ga::unit(j)), ek = g3::vec(ga::unit(k));
      if (j == k) {
        EXPECT_LT(g3::max_abs(ej * ek - g3::scalar(1.0)), kTol);
      } else {
        EXPECT_LT(g3::max_abs(ej * ek + ek * ej), kTol);
      }
    }
  std::mt19937_64 rng(101);
  for (int n = 0; n < 50; ++n) {
    const g3::MV a = random_mv(rng), b = random_mv(rng), c = random_mv(rng);
    EXPECT_LT(g3::max_abs((a * b) * c - a * (b * c)), 1e-12);     // (2.4)
    EXPECT_LT(g3::max_abs(g3::rev(a * b) - g3::rev(b) * g3::rev(a)), 1e-12);  // (2.15)
    const ga::Vec3 u = random_vec(rng), v = random_vec(rng);
    // a.b = 1/2 (ab + ba) (2.26, r = 1) is the scalar ga::dot, and u^2 = |u|^2 (2.12).
    EXPECT_LT(g3::max_abs(0.5 * (g3::vec(u) * g3::vec(v) + g3::vec(v) * g3::vec(u)) -
                          g3::scalar(ga::dot(u, v))), kTol);
    EXPECT_LT(g3::max_abs(g3::vec(u) * g3::vec(u) - g3::scalar(ga::norm(u) * ga::norm(u))), kTol);
  }
}

TEST(G3Reference, PseudoscalarReverseIsMinusI_2_41) {
  EXPECT_LT(g3::max_abs(g3::rev(g3::I()) + g3::I()), kTol);
  EXPECT_EQ(g3::I().c[g3::E123], 1.0);  // i = e1 e2 e3 is the basis trivector
}

TEST(G3Reference, PseudoscalarSquaresToMinusOne_2_42) {
  EXPECT_LT(g3::max_abs(g3::I() * g3::I() + g3::scalar(1.0)), kTol);
}

TEST(G3Reference, PseudoscalarCommutesWithEverything_2_43) {
  std::mt19937_64 rng(243);
  for (int n = 0; n < 100; ++n) {
    const g3::MV a = random_mv(rng);
    EXPECT_LT(g3::max_abs(g3::I() * a - a * g3::I()), 1e-12);
  }
  // whereas a bivector does not commute with a vector: the test above can fail
  const g3::MV e12 = g3::vec(ga::unit(0)) * g3::vec(ga::unit(1));
  EXPECT_GT(g3::max_abs(e12 * g3::vec(ga::unit(0)) - g3::vec(ga::unit(0)) * e12), 1.0);
}

// a^b^c, computed as the antisymmetrized geometric product 1/6 sum sign(s) s(a)s(b)s(c), is
// lambda i with lambda = (a x b).c, and has no other grade (2.44), (C5).
TEST(G3Reference, TripleWedgeIsMultipleOfI_2_44) {
  std::mt19937_64 rng(244);
  for (int n = 0; n < 100; ++n) {
    const g3::MV a = g3::vec(random_vec(rng)), b = g3::vec(random_vec(rng)), c = g3::vec(random_vec(rng));
    const g3::MV wedge = (1.0 / 6.0) * (a * b * c + b * c * a + c * a * b - b * a * c - a * c * b - c * b * a);
    const double lambda = ga::dot(ga::cross(g3::vec_part(a), g3::vec_part(b)), g3::vec_part(c));
    EXPECT_LT(g3::max_abs(wedge - lambda * g3::I()), 1e-12);
    EXPECT_LT(g3::max_abs(wedge - g3::part(a * b * c, 3)), 1e-12);  // a^b^c = <abc>_3 (2.22)
  }
}

// a^b = 1/2 (ab - ba) (2.27, r = 1) equals i (a x b) with ga::cross (2.45).
TEST(G3Reference, WedgeIsDualOfCross_2_45) {
  std::mt19937_64 rng(245);
  for (int n = 0; n < 100; ++n) {
    const ga::Vec3 a = random_vec(rng), b = random_vec(rng);
    const g3::MV wedge = 0.5 * (g3::vec(a) * g3::vec(b) - g3::vec(b) * g3::vec(a));
    EXPECT_LT(g3::max_abs(wedge - g3::I() * g3::vec(ga::cross(a, b))), kTol);
  }
}

// ga::operator*(Spinor, Spinor), i.e. formula (2.46)/(2.70), is the G3 product
// (a1 + i b1)(a2 + i b2); checked also for non-unit spinors (the formula is bilinear).
TEST(G3Reference, SpinorProductFormula_2_46_2_70) {
  std::mt19937_64 rng(246);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const ga::Spinor r1{n(rng), random_vec(rng)}, r2{n(rng), random_vec(rng)};
    EXPECT_LT(g3::max_abs(g3::mv(r1 * r2) - g3::mv(r1) * g3::mv(r2)), 1e-12);
  }
}

// (a x b).c = a.(b x c) (2.47), and both are the trivector coefficient of a b c.
TEST(G3Reference, TripleProductIdentity_2_47) {
  std::mt19937_64 rng(247);
  for (int n = 0; n < 100; ++n) {
    const ga::Vec3 a = random_vec(rng), b = random_vec(rng), c = random_vec(rng);
    const double lhs = ga::dot(ga::cross(a, b), c), rhs = ga::dot(a, ga::cross(b, c));
    EXPECT_NEAR(lhs, rhs, 1e-13);
    EXPECT_NEAR(lhs, (g3::vec(a) * g3::vec(b) * g3::vec(c)).c[g3::E123], 1e-12);
  }
}

// ga::reverse is G3 reversion; rotate(R, v) is the sandwich R^dagger v R (2.60), (2.64), a pure
// vector; rotate_inverse(R, v) is R v R^dagger; norm2(R) = <R^dagger R>_0 (2.28).
TEST(G3Reference, RotateIsTheReversionSandwich_2_64) {
  std::mt19937_64 rng(264);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 v = random_vec(rng);
    const g3::MV R = g3::mv(r);
    EXPECT_LT(g3::max_abs(g3::mv(ga::reverse(r)) - g3::rev(R)), kTol);
    EXPECT_LT(g3::max_abs(g3::rev(R) * g3::vec(v) * R - g3::vec(ga::rotate(r, v))), 1e-13);
    EXPECT_LT(g3::max_abs(R * g3::vec(v) * g3::rev(R) - g3::vec(ga::rotate_inverse(r, v))), 1e-13);
    EXPECT_NEAR(ga::norm2(r), (g3::rev(R) * R).c[g3::S], kTol);
    EXPECT_LT(g3::max_abs(g3::rev(R) * R - g3::scalar(1.0)), kTol);  // (2.61)
  }
}

// times_i(R, w) is the G3 product R i w (= Rbar w).
TEST(G3Reference, TimesIIsRTimesIW) {
  std::mt19937_64 rng(278);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 w = random_vec(rng);
    EXPECT_LT(g3::max_abs(g3::mv(ga::times_i(r, w)) - g3::mv(r) * g3::I() * g3::vec(w)), kTol);
  }
}

// ================================================================================================
// 2. Rotations (2.59)-(2.70), (2.109)-(2.111).
// ================================================================================================

TEST(Rotation, PreservesInnerProducts_2_59) {
  std::mt19937_64 rng(259);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 x = random_vec(rng), y = random_vec(rng);
    EXPECT_NEAR(ga::dot(ga::rotate(r, x), ga::rotate(r, y)), ga::dot(x, y), 1e-13);
    // a rotation, not a reflection: orientation (the triple product) is preserved too
    EXPECT_NEAR(ga::dot(ga::cross(ga::rotate(r, x), ga::rotate(r, y)), ga::rotate(r, ga::cross(x, y))),
                ga::dot(ga::cross(x, y), ga::cross(x, y)), 1e-12);
  }
}

TEST(Rotation, RotateInverseIsTheInverse) {
  std::mt19937_64 rng(260);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 v = random_vec(rng);
    EXPECT_LT(dist(ga::rotate_inverse(r, ga::rotate(r, v)), v), kTol);
    EXPECT_LT(dist(ga::rotate(r, ga::rotate_inverse(r, v)), v), kTol);
    EXPECT_LT(dist(ga::rotate_inverse(r, v), ga::rotate(ga::reverse(r), v)), kTol);
  }
}

TEST(Rotation, MatrixTimesVectorIsRotate_2_110) {
  std::mt19937_64 rng(2110);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 v = random_vec(rng);
    const Mat3 m = ga::matrix(r);
    EXPECT_LT(dist(mul(m, v), ga::rotate(r, v)), kTol);
    // Mat^-1 = Mat^T (2.111): Mat^T v is rotate_inverse
    const Mat3 mt = {{{m[0][0], m[1][0], m[2][0]}, {m[0][1], m[1][1], m[2][1]}, {m[0][2], m[1][2], m[2][2]}}};
    EXPECT_LT(dist(mul(mt, v), ga::rotate_inverse(r, v)), kTol);
  }
}

// rotate(R1 R2, v) = rotate(R2, rotate(R1, v)) (2.69): R1 acts first; Mat(R1 R2) = Mat(R2) Mat(R1).
TEST(Rotation, ProductAppliesTheLeftFactorFirst_2_69) {
  std::mt19937_64 rng(269);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r1 = random_spinor(rng), r2 = random_spinor(rng);
    const ga::Vec3 v = random_vec(rng);
    EXPECT_LT(dist(ga::rotate(r1 * r2, v), ga::rotate(r2, ga::rotate(r1, v))), 1e-13);
    EXPECT_LT(dist(ga::matrix(r1 * r2), mul(ga::matrix(r2), ga::matrix(r1))), 1e-13);
  }
  // the other order is a different rotation (so the assertion above can fail)
  const ga::Spinor r1 = ga::from_axis_angle(ga::unit(0), 1.0), r2 = ga::from_axis_angle(ga::unit(1), 1.0);
  EXPECT_GT(dist(ga::matrix(r1 * r2), mul(ga::matrix(r1), ga::matrix(r2))), 0.1);
}

// Mat(R) equals the standard matrix of the Hamilton quaternion q = (a, b), built here from the
// quaternion product alone (column k = q e_k q*), and the thesis' (2.109)/(2.110) as printed.
// Hence rotate(R, v) = q v q*, R^dagger <-> q, and the spinor product R1 R2 (2.70) is the
// Hamilton product q2 q1 (reversed order).
TEST(Rotation, MatrixIsTheHamiltonQuaternionMatrix) {
  std::mt19937_64 rng(2109);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng), r2 = random_spinor(rng);
    const Mat3 m = ga::matrix(r);
    EXPECT_LT(dist(m, hamilton_matrix(quat(r))), 1e-13);

    // (2.109): r_jk = (2a^2 - 1) d_jk - 2 sum_i a b_i e_i.(e_j x e_k) + 2 b_j b_k
    Mat3 m109{};
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        double eps = 0;
        for (int i = 0; i < 3; ++i) eps += r.b[i] * ga::dot(ga::unit(i), ga::cross(ga::unit(j), ga::unit(k)));
        m109[j][k] = (2 * r.a * r.a - 1) * (j == k ? 1.0 : 0.0) - 2 * r.a * eps + 2 * r.b[j] * r.b[k];
      }
    EXPECT_LT(dist(m, m109), 1e-13);

    const Quat q12 = hamilton(quat(r2), quat(r));  // q2 q1
    const ga::Spinor p = r * r2;
    EXPECT_NEAR(p.a, q12.w, kTol);
    EXPECT_LT(dist(p.b, ga::Vec3{q12.x, q12.y, q12.z}), kTol);
  }
  // and not q1 q2 (generic spinors do not commute)
  const ga::Spinor r1 = ga::from_axis_angle(ga::unit(0), 1.0), r2 = ga::from_axis_angle(ga::unit(1), 1.0);
  const Quat q = hamilton(quat(r1), quat(r2));
  EXPECT_GT(dist((r1 * r2).b, ga::Vec3{q.x, q.y, q.z}), 0.1);
}

// R = cos(phi/2) + i sin(phi/2) n is the rotation by +phi about n, right-handed (2.63).
TEST(Rotation, AxisAngleIsRightHanded_2_63) {
  for (double phi : {0.3, 1.0, 2.0, -0.7, std::numbers::pi}) {
    const ga::Vec3 r = ga::rotate(ga::from_axis_angle(ga::unit(2), phi), ga::unit(0));
    EXPECT_LT(dist(r, ga::Vec3{std::cos(phi), std::sin(phi), 0.0}), kTol) << phi;
  }
  std::mt19937_64 rng(263);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int k = 0; k < 100; ++k) {  // Rodrigues' formula
    const ga::Vec3 n = unit_vec(random_vec(rng)), v = random_vec(rng);
    const double phi = u(rng);
    const ga::Vec3 expect = std::cos(phi) * v + std::sin(phi) * ga::cross(n, v) +
                            (1 - std::cos(phi)) * ga::dot(n, v) * n;
    EXPECT_LT(dist(ga::rotate(ga::from_axis_angle(n, phi), v), expect), 1e-13);
  }
}

// Planar models: R = a + i b e3 (2 components), a = cos(phi/2), b = sin(phi/2); products stay planar
// and the angles add; e1-e2 vectors stay in the e1-e2 plane.
TEST(Rotation, PlanarRotationsAboutE3) {
  const double p1 = 0.8, p2 = -2.1;
  const ga::Spinor r1 = ga::from_axis_angle(ga::unit(2), p1), r2 = ga::from_axis_angle(ga::unit(2), p2);
  EXPECT_EQ(r1.b.x, 0.0);
  EXPECT_EQ(r1.b.y, 0.0);
  EXPECT_DOUBLE_EQ(r1.b.z, std::sin(0.5 * p1));
  const ga::Spinor r = r1 * r2;
  EXPECT_EQ(r.b.x, 0.0);
  EXPECT_EQ(r.b.y, 0.0);
  EXPECT_NEAR(r.a, std::cos(0.5 * (p1 + p2)), kTol);
  EXPECT_NEAR(r.b.z, std::sin(0.5 * (p1 + p2)), kTol);
  const ga::Vec3 e2 = ga::rotate(r1, ga::unit(1));
  EXPECT_LT(dist(e2, ga::Vec3{-std::sin(p1), std::cos(p1), 0.0}), kTol);
}

// ================================================================================================
// 3. The 4x4 product matrix [R1 | R1bar] (2.112)-(2.115).
// ================================================================================================

TEST(ProductMatrix, ColumnFormOfTheProduct_2_113) {
  std::mt19937_64 rng(2113);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r1 = random_spinor(rng), r2 = random_spinor(rng);
    const auto p = ga::product_matrix(r1);
    const auto x = col(r2), expect = col(r1 * r2);
    for (int j = 0; j < 4; ++j) {
      double s = 0;
      for (int k = 0; k < 4; ++k) s += p[j][k] * x[k];
      EXPECT_NEAR(s, expect[j], kTol);
    }
  }
}

// Column 0 is R1 = [a; b], columns 1..3 are rbar_column(R1, k) = R1 i e_k, which is the Rbar of
// docs/notation.md (the OCR of (2.112) is garbled):
// [[-b1,-b2,-b3],[a,b3,-b2],[-b3,a,b1],[b2,-b1,a]] (written out here).
// For unit R, Rbar^T R = 0 and Rbar^T Rbar = 1 (the 4x4 matrix is orthogonal).
TEST(ProductMatrix, ColumnsAreRAndRbar_2_112) {
  std::mt19937_64 rng(2112);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const double a = r.a, b1 = r.b.x, b2 = r.b.y, b3 = r.b.z;
    const double rbar[4][3] = {{-b1, -b2, -b3}, {a, b3, -b2}, {-b3, a, b1}, {b2, -b1, a}};
    const auto p = ga::product_matrix(r);
    const auto c0 = col(r);
    for (int j = 0; j < 4; ++j) EXPECT_EQ(p[j][0], c0[j]);
    for (int k = 0; k < 3; ++k) {
      const auto ck = col(ga::rbar_column(r, k));
      for (int j = 0; j < 4; ++j) {
        EXPECT_EQ(p[j][k + 1], rbar[j][k]) << j << "," << k;
        EXPECT_NEAR(ck[j], rbar[j][k], kTol) << j << "," << k;
      }
    }
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        double s = 0;
        for (int l = 0; l < 4; ++l) s += p[l][j] * p[l][k];
        EXPECT_NEAR(s, j == k ? 1.0 : 0.0, kTol);
      }
  }
}

// ================================================================================================
// 4. Angular velocity (2.71)-(2.81) against central differences.
// ================================================================================================

// A smooth unit-spinor curve: the product of two time-dependent axis-angle spinors.
ga::Spinor curve(double t) {
  const ga::Vec3 n = unit_vec({std::cos(0.7 * t), std::sin(1.3 * t), 0.5 + 0.2 * t});
  const ga::Vec3 m = unit_vec({std::sin(0.9 * t) + 0.2, 0.6, std::cos(0.5 * t)});
  return ga::from_axis_angle(n, 0.4 + 1.1 * t + 0.3 * t * t) * ga::from_axis_angle(m, -0.8 + 0.7 * std::sin(1.7 * t));
}
ga::Spinor curve_dot(double t) { return (1.0 / (2 * kH)) * (curve(t + kH) - curve(t - kH)); }

// omega from [omega]_x = dMat/dt Mat^T (finite differences of the rotation matrix only).
ga::Vec3 omega_from_matrix(double t) {
  const Mat3 mp = ga::matrix(curve(t + kH)), mm = ga::matrix(curve(t - kH)), m = ga::matrix(curve(t));
  Mat3 w{};
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) w[j][k] += (mp[j][l] - mm[j][l]) / (2 * kH) * m[k][l];
  for (int j = 0; j < 3; ++j)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(w[j][k], -w[k][j], kFdTol);  // skew
  return {w[2][1], w[0][2], w[1][0]};
}

const double kTimes[] = {0.0, 0.37, 1.2, 2.5, -1.9};

// omega = -2 i R^dagger dR/dt (2.81) (a pure vector: its trivector part -2 <R^dagger dR/dt>_0
// vanishes by (2.80)); = 2 (a db - da b + b x db); = the omega of dMat Mat^T; and dR/dt = 1/2 R i omega
// (2.78) = 1/2 times_i(R, omega).
TEST(AngularVelocity, MatchesFiniteDifferences_2_78_2_81) {
  for (double t : kTimes) {
    const ga::Spinor r = curve(t), rd = curve_dot(t);
    const ga::Vec3 w = omega_from_matrix(t);
    const g3::MV wg = -2.0 * g3::I() * g3::rev(g3::mv(r)) * g3::mv(rd);
    EXPECT_LT(g3::max_abs(wg - g3::vec(w)), kFdTol) << t;  // also: no scalar/bivector/trivector part
    const ga::Vec3 w281 = 2.0 * (r.a * rd.b - rd.a * r.b + ga::cross(r.b, rd.b));
    EXPECT_LT(dist(w281, w), kFdTol) << t;
    EXPECT_LT(dist(rd, 0.5 * ga::times_i(r, w)), kFdTol) << t;
    EXPECT_GT(ga::norm(w), 0.5);  // a non-trivial motion
  }
}

// omega is the WORLD angular velocity: d/dt rotate(R, v') = omega x rotate(R, v') for a fixed body
// vector v' (2.75), (2.77). The body angular velocity omega' = rotate_inverse(R, omega) = R omega R^dagger
// satisfies dR/dt = 1/2 i omega' R instead, and does not fit (2.77).
TEST(AngularVelocity, IsTheWorldAngularVelocity_2_77) {
  std::mt19937_64 rng(277);
  for (double t : kTimes) {
    const ga::Vec3 vb = random_vec(rng);
    const ga::Spinor r = curve(t);
    const ga::Vec3 w = omega_from_matrix(t);
    const ga::Vec3 rdot = (1.0 / (2 * kH)) * (ga::rotate(curve(t + kH), vb) - ga::rotate(curve(t - kH), vb));
    EXPECT_LT(dist(rdot, ga::cross(w, ga::rotate(r, vb))), kFdTol) << t;

    const ga::Vec3 wb = ga::rotate_inverse(r, w);
    EXPECT_GT(dist(rdot, ga::cross(wb, ga::rotate(r, vb))), 1e-3) << t;
    const g3::MV lhs = g3::mv(curve_dot(t)), rhs = 0.5 * g3::I() * g3::vec(wb) * g3::mv(r);
    EXPECT_LT(g3::max_abs(lhs - rhs), kFdTol) << t;
  }
}

// ================================================================================================
// 5. Spinor update (3.47).
// ================================================================================================

TEST(SpinorUpdate, IsUnit_3_47) {
  std::mt19937_64 rng(347);
  for (double scale : {1e-6, 1e-2, 0.3, 2.0, 10.0})
    for (int n = 0; n < 50; ++n) {
      const ga::Spinor u = ga::update(random_spinor(rng), random_vec(rng, scale));
      EXPECT_NEAR(ga::norm2(u), 1.0, 1e-14);
    }
}

// update(R, d) = R * from_axis_angle(d/|d|, 2 atan(|d|/2)) exactly: the increment d is a WORLD
// rotation applied AFTER R (right factor in the spinor product). Against the exact increment
// from_axis_angle(d/|d|, |d|) the error is |d|^3/24 + O(|d|^5): (3.47) is right to second order.
TEST(SpinorUpdate, IsAWorldIncrementAppliedAfterR_3_47) {
  std::mt19937_64 rng(3471);
  for (int n = 0; n < 50; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 d = random_vec(rng, 0.5);
    const ga::Vec3 nd = unit_vec(d);
    const double s = ga::norm(d);
    EXPECT_LT(dist(ga::update(r, d), r * ga::from_axis_angle(nd, 2 * std::atan(0.5 * s))), 1e-14);
    const ga::Vec3 v = random_vec(rng);  // world interpretation
    EXPECT_LT(dist(ga::rotate(ga::update(r, d), v),
                   ga::rotate(ga::from_axis_angle(nd, 2 * std::atan(0.5 * s)), ga::rotate(r, v))), 1e-13);
    for (double h : {0.1, 0.05, 0.025, 0.0125}) {
      const double err = dist(ga::update(r, h * nd), r * ga::from_axis_angle(nd, h));
      EXPECT_NEAR(err / (h * h * h), 1.0 / 24.0, 0.01 / 24.0) << h;
    }
  }
  // the other order R' = increment * R is wrong at first order in |d|
  const ga::Spinor r = ga::from_axis_angle(ga::unit(0), 1.0);
  for (double h : {0.1, 0.01, 0.001}) {
    const ga::Vec3 d = h * ga::unit(1);
    EXPECT_GT(dist(ga::update(r, d), ga::from_axis_angle(ga::unit(1), h) * r), 0.4 * h) << h;
  }
}

// Integrating dR/dt = 1/2 R i omega with R <- update(R, omega h) for constant omega converges to
// the exact R0 * from_axis_angle(omega/|omega|, |omega| T), at second order in h: every step turns
// by 2 atan(|omega| h/2) about the same axis, so the error is exactly 2 |sin(delta/4)|,
// delta = |omega| T - 2 N atan(|omega| h/2) ~ |omega|^3 T h^2/12.
TEST(SpinorUpdate, IntegrationConvergesForConstantOmega) {
  std::mt19937_64 rng(3472);
  const ga::Spinor r0 = random_spinor(rng);
  const ga::Vec3 w{0.3, -1.1, 0.7};
  const double wn = ga::norm(w), T = 1.0;
  const ga::Spinor exact = r0 * ga::from_axis_angle(unit_vec(w), wn * T);
  double prev = 0;
  for (int steps : {10, 20, 40, 80, 160}) {
    const double h = T / steps;
    ga::Spinor r = r0;
    for (int k = 0; k < steps; ++k) r = ga::update(r, h * w);
    const double err = dist(r, exact);
    const double delta = wn * T - 2 * steps * std::atan(0.5 * wn * h);
    EXPECT_NEAR(err, 2 * std::abs(std::sin(0.25 * delta)), 1e-12) << steps;
    if (prev > 0) {
      EXPECT_GT(prev / err, 3.9) << steps;  // halving h quarters the error
    }
    prev = err;
  }
  EXPECT_LT(prev, 1e-5);
}

// ================================================================================================
// 6. Double cover: R and -R are the same rotation.
// ================================================================================================

TEST(DoubleCover, MinusRIsTheSameRotation) {
  std::mt19937_64 rng(600);
  for (int n = 0; n < 100; ++n) {
    const ga::Spinor r = random_spinor(rng);
    const ga::Vec3 v = random_vec(rng), d = random_vec(rng, 0.3);
    EXPECT_EQ(ga::matrix(r), ga::matrix(-r));
    EXPECT_EQ(ga::rotate(r, v), ga::rotate(-r, v));
    EXPECT_TRUE(ga::same_rotation(r, -r, 1e-15));
    EXPECT_TRUE(ga::same_rotation(r, r, 0.0));
    const ga::Spinor u = ga::update(r, d), um = ga::update(-r, d);
    EXPECT_EQ(um.a, -u.a);
    EXPECT_EQ(um.b, -u.b);
    // a different rotation is detected, whichever sign it carries
    const ga::Spinor s = r * ga::from_axis_angle(unit_vec(random_vec(rng)), 1e-3);  // |R - S| ~ 5e-4
    EXPECT_FALSE(ga::same_rotation(r, s, 1e-4));
    EXPECT_FALSE(ga::same_rotation(r, -s, 1e-4));
    EXPECT_TRUE(ga::same_rotation(r, -s, 1e-3));
  }
}

// dot4(S, R) > 0 iff R (not -R) is the closer representative: |S - R|^2 = 2 - 2 dot4, |S + R|^2 =
// 2 + 2 dot4. A residual S - sign(dot4(S, R)) R is therefore never longer than sqrt(2).
TEST(DoubleCover, Dot4SignPicksTheCloserRepresentative) {
  std::mt19937_64 rng(601);
  for (int n = 0; n < 200; ++n) {
    const ga::Spinor s = random_spinor(rng), r = random_spinor(rng);
    const double c = ga::dot4(s, r);
    EXPECT_EQ(c > 0, dist(s, r) < dist(s, -r));
    EXPECT_NEAR(dist(s, r) * dist(s, r), 2 - 2 * c, 1e-13);
    const ga::Spinor res = s - (c >= 0 ? 1.0 : -1.0) * r;
    EXPECT_LE(std::sqrt(ga::norm2(res)), std::sqrt(2.0) + 1e-15);
    EXPECT_NEAR(std::sqrt(ga::norm2(res)), std::min(dist(s, r), dist(s, -r)), 1e-15);
  }
}

// ================================================================================================
// 7. Rigid displacements (2.82)-(2.90).
// ================================================================================================

ga::Displacement random_displacement(std::mt19937_64& rng) { return {random_spinor(rng), random_vec(rng)}; }

TEST(Displacement, CompositionAppliesTheRightFactorFirst) {
  std::mt19937_64 rng(700);
  for (int n = 0; n < 100; ++n) {
    const ga::Displacement d1 = random_displacement(rng), d2 = random_displacement(rng);
    const ga::Vec3 p = random_vec(rng);
    EXPECT_LT(dist(ga::apply(d1 * d2, p), ga::apply(d1, ga::apply(d2, p))), 1e-13);
    EXPECT_LT(dist((d1 * d2).r, d2.r * d1.r), kTol);  // the rotation acting first is the left spinor
  }
}

TEST(Displacement, InverseTimesDIsTheIdentity) {
  std::mt19937_64 rng(701);
  for (int n = 0; n < 100; ++n) {
    const ga::Displacement d = random_displacement(rng);
    const ga::Vec3 p = random_vec(rng);
    EXPECT_LT(dist(ga::apply(ga::inverse(d) * d, p), p), 1e-13);
    EXPECT_LT(dist(ga::apply(d * ga::inverse(d), p), p), 1e-13);
    EXPECT_LT(dist(ga::apply(ga::inverse(d), ga::apply(d, p)), p), 1e-13);
    const ga::Displacement id = ga::inverse(d) * d;
    EXPECT_TRUE(ga::same_rotation(id.r, ga::Spinor{}, 1e-14));
    EXPECT_LT(ga::norm(id.a), 1e-14 * 10);
  }
}

// (2.84)/(2.85) as printed, evaluated with G3 products:
//   {R'2|a'2}{R'1|a'1} p' = R'2^dagger (R'1^dagger p' R'1 + a'1) R'2 + a'2
//                        = {R'1 R'2 | R'2^dagger a'1 R'2 + a'2} p',
// and ga::operator*(d2, d1) is that displacement.
TEST(Displacement, CompositeMatchesThesis_2_84) {
  std::mt19937_64 rng(284);
  for (int n = 0; n < 100; ++n) {
    const ga::Displacement d1 = random_displacement(rng), d2 = random_displacement(rng);
    const ga::Vec3 p = random_vec(rng);
    const g3::MV R1 = g3::mv(d1.r), R2 = g3::mv(d2.r);
    const g3::MV stepwise = g3::rev(R2) * (g3::rev(R1) * g3::vec(p) * R1 + g3::vec(d1.a)) * R2 + g3::vec(d2.a);
    const g3::MV R = R1 * R2;
    const g3::MV a = g3::rev(R2) * g3::vec(d1.a) * R2 + g3::vec(d2.a);
    EXPECT_LT(g3::max_abs(g3::rev(R) * g3::vec(p) * R + a - stepwise), 1e-12);
    const ga::Displacement c = d2 * d1;
    EXPECT_LT(g3::max_abs(g3::mv(c.r) - R), kTol);
    EXPECT_LT(g3::max_abs(g3::vec(c.a) - a), 1e-13);
    EXPECT_LT(g3::max_abs(g3::vec(ga::apply(c, p)) - stepwise), 1e-12);
  }
}

// Chain of n consecutive displacements (2.86)-(2.90). Index conventions (Fig. 2.8, Remark 2.1):
//  * D_j = {R'_j | a'_j}, j = 1..n, maps coordinates in frame j to coordinates in frame j+1;
//    frame n+1 is the unprimed (world) frame. D_1 acts first: {R|a} = D_n ... D_2 D_1 (2.86),
//    i.e. D_n * ... * D_1 with ga::operator*.
//  * ^iR = R'_i R'_{i+1} ... R'_n (2.87) (spinor product, R'_i acts first), ^{n+1}R = 1;
//    ^i a = sum_{j=i..n} ^{j+1}R-rotate(a'_j) (2.88; the OCR's "^{j+1}R^dagger a'_{j+1} R" means
//    ^{j+1}R^dagger a'_j ^{j+1}R), ^{n+1}a = 0.
//  * Recursion (2.90), i = n..1: ^iR = R'_i ^{i+1}R, ^i a = ^{i+1}a + rotate(^{i+1}R, a'_i).
//  * {^iR | ^ia} = D_n ... D_i maps frame i to the world frame; {R|a} = {^1R | ^1a} (2.89).
TEST(Displacement, ChainRecursion_2_90) {
  std::mt19937_64 rng(290);
  constexpr int n = 4;
  for (int trial = 0; trial < 20; ++trial) {
    std::array<ga::Displacement, n + 2> d{};  // d[1..n]
    for (int j = 1; j <= n; ++j) d[j] = random_displacement(rng);

    std::array<ga::Spinor, n + 2> R{};  // ^iR, i = 1..n+1
    std::array<ga::Vec3, n + 2> a{};    // ^ia
    R[n + 1] = ga::Spinor{};
    a[n + 1] = ga::Vec3{};
    for (int i = n; i >= 1; --i) {
      R[i] = d[i].r * R[i + 1];
      a[i] = a[i + 1] + ga::rotate(R[i + 1], d[i].a);
    }

    for (int i = 1; i <= n; ++i) {
      ga::Displacement direct = d[n];
      for (int j = n - 1; j >= i; --j) direct = direct * d[j];  // D_n ... D_i
      EXPECT_LT(dist(direct.r, R[i]), 1e-13) << i;  // same spinor, sign included
      EXPECT_LT(dist(direct.a, a[i]), 1e-13) << i;

      g3::MV prod = g3::scalar(1.0);  // (2.87) as a G3 product
      for (int j = i; j <= n; ++j) prod = prod * g3::mv(d[j].r);
      EXPECT_LT(g3::max_abs(prod - g3::mv(R[i])), 1e-13) << i;
      ga::Vec3 sum{};  // (2.88)
      for (int j = i; j <= n; ++j) sum += ga::rotate(R[j + 1], d[j].a);
      EXPECT_LT(dist(sum, a[i]), 1e-13) << i;
    }

    const ga::Vec3 p = random_vec(rng);  // (2.89): the chain applied point by point
    ga::Vec3 q = p;
    for (int j = 1; j <= n; ++j) q = ga::apply(d[j], q);
    EXPECT_LT(dist(ga::apply({R[1], a[1]}, p), q), 1e-13);
  }
}

// Velocities of the chain (2.92)/(2.93), (D1), (D2), against central differences. With
// dR'_j/dt = 1/2 R'_j i omega'_j (omega'_j: rotational velocity of frame j relative to frame j+1,
// in frame j+1's coordinates), the world velocities of {^iR|^ia} are, for i = n..1,
//   ^i omega = ^{i+1} omega + rotate(^{i+1}R, omega'_i),
//   d(^ia)/dt = d(^{i+1}a)/dt + ^{i+1} omega x rotate(^{i+1}R, a'_i) + rotate(^{i+1}R, da'_i/dt)
// (the OCR of (2.93) prints the last term with a'_i; it is the derivative da'_i/dt, cf. (D2.1)).
TEST(Displacement, ChainVelocityRecursion_2_93) {
  constexpr int n = 4;
  auto link = [](int j, double t) {  // smooth, time-dependent D_j(t)
    const ga::Vec3 ax = unit_vec({std::cos(0.3 * j + 0.5 * t), std::sin(0.7 * j * t + 0.2), 0.4 * j - 0.9});
    const ga::Vec3 a{std::sin(t + j), 0.3 * j * std::cos(0.8 * t), 0.2 * t * t - 0.5 * j};
    return ga::Displacement{ga::from_axis_angle(ax, 0.5 * j + (1.0 + 0.2 * j) * t), a};
  };
  auto chain = [&](int i, double t) {  // D_n ... D_i
    ga::Displacement c = link(n, t);
    for (int j = n - 1; j >= i; --j) c = c * link(j, t);
    return c;
  };
  for (double t : {0.0, 0.6, 1.7}) {
    std::array<ga::Vec3, n + 2> w{}, ad{};  // ^i omega, d(^ia)/dt; zero at n+1
    for (int i = n; i >= 1; --i) {
      const ga::Spinor rip1 = i < n ? chain(i + 1, t).r : ga::Spinor{};
      const ga::Spinor rd = (1.0 / (2 * kH)) * (link(i, t + kH).r - link(i, t - kH).r);
      const ga::Vec3 wl = g3::vec_part(-2.0 * g3::I() * g3::rev(g3::mv(link(i, t).r)) * g3::mv(rd));  // (2.81)
      const ga::Vec3 al = (1.0 / (2 * kH)) * (link(i, t + kH).a - link(i, t - kH).a);
      const ga::Vec3 ra = ga::rotate(rip1, link(i, t).a);
      w[i] = w[i + 1] + ga::rotate(rip1, wl);
      ad[i] = ad[i + 1] + ga::cross(w[i + 1], ra) + ga::rotate(rip1, al);
    }
    for (int i = 1; i <= n; ++i) {
      const ga::Displacement c = chain(i, t), cp = chain(i, t + kH), cm = chain(i, t - kH);
      const ga::Spinor rd = (1.0 / (2 * kH)) * (cp.r - cm.r);
      EXPECT_LT(dist(rd, 0.5 * ga::times_i(c.r, w[i])), kFdTol) << i << " " << t;  // (2.91), (D1)
      EXPECT_LT(dist((1.0 / (2 * kH)) * (cp.a - cm.a), ad[i]), kFdTol) << i << " " << t;
    }
  }
}

}  // namespace
