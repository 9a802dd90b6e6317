// Internal to mechanics: the row emitters shared by the tasks. Every emitter runs twice with the
// same control flow — once recording the pattern (Task constructor), once writing values (fill) —
// so structure and values cannot disagree. Which entries exist depends on the model only.
#pragma once

#include <span>
#include <vector>

#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/task.hpp"

namespace dyadic::mechanics::detail {

class RowSink {
 public:
  /// Recording sink for a task with m rows.
  explicit RowSink(int m) : b_nz(m, 0), recording_(true) {}
  /// Writing sink: slot[e] is the CSR position of the e-th emitted entry; `first`: the emission
  /// index of the first entry written (an emitter run for a part of the rows).
  RowSink(std::span<const int> slot, std::span<double> a, std::span<double> b, int first = 0)
      : recording_(false), slot_(slot.data()), a_(a.data()), b_(b.data()), e_(first) {}

  void add(int row, int col, double v) {
    if (recording_) rows.push_back(row), cols.push_back(col);
    else a_[slot_[e_]] = v;
    ++e_;
  }
  void rhs(int row, double v) {
    if (recording_) b_nz[row] = 1;
    else b_[row] = v;
  }
  bool recording() const { return recording_; }

  std::vector<int> rows, cols;  ///< recorded coordinates
  std::vector<char> b_nz;       ///< recorded structure of b

 private:
  bool recording_;
  const int* slot_ = nullptr;
  double* a_ = nullptr;
  double* b_ = nullptr;
  int e_ = 0;
};

/// Which derivative the hinge rows are written for: positions (increments, residual rhs),
/// velocities (no rhs) or accelerations (rhs g_a, h_a).
enum class Level { position, velocity, acceleration };

/// Spinor rows (3.43) of every hinge, rows from `row` on (advanced).
void spinor_rows(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin, RowSink& sink,
                 int& row);
/// Rotation rows (3.55) / (3.63) of every hinge.
void rotation_rows(const model::Model& m, const Layout& L, const Kinematics& kin, Level level, RowSink& sink, int& row);
/// Translation rows (3.44) / (3.56) / (3.64) of every hinge.
void translation_rows(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin, Level level,
                      RowSink& sink, int& row);
/// Newton-Euler rows (3.92), (3.93) of every body. `body_forces`: b in every Newton row (the
/// pattern), with `body_force` (per body, may be empty: none) next to gravity.
void body_dynamics_rows(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin,
                        bool body_forces, std::span<const ga::Vec3> body_force, RowSink& sink, int& row);
/// Force and torque rows (3.73), (3.74) of every dof; rest_a/rest_b: spinor of each pin's spring rest.
/// `sliding`: per dof, sgn(v) of a sliding tangential contact dof (else 0; may be empty).
/// `slope`: per dof, the ground's slope under a tangential contact dof (Task::fill; may be empty).
void joint_force_rows(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin,
                      std::span<const double> rest_a, std::span<const double> rest_b, std::span<const double> sliding,
                      std::span<const double> slope, RowSink& sink, int& row);
/// The row of dof d alone (joint_force_rows runs it for every dof in order).
void joint_force_row(const model::Model& m, const Layout& L, const model::State& st, const Kinematics& kin,
                     std::span<const double> rest_a, std::span<const double> rest_b, std::span<const double> sliding,
                     std::span<const double> slope, int d, RowSink& sink, int row);

/// Component c of a spinor in the order (a, b1, b2, b3).
inline double spinor_component(const ga::Spinor& s, int c) { return c == 0 ? s.a : s.b[c - 1]; }

}  // namespace dyadic::mechanics::detail
