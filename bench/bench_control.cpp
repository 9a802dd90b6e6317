// One control cycle of the cart-pole hierarchical controller (examples/cartpole/cases/nominal.yaml,
// src/dyadic/control/cartpole_controller.hpp) and of each of its nodes, against the Åström–Furuta
// baseline's step and a dense LDLT solve of the dynamical task's normal equations, in one run.
//
// The replay of a closed-loop run (bench/control_replay.hpp): the measurements of the first
// kWindow samples of the nominal swing-up, replayed from a reset graph (u checked at setup).
//
//   BM_ControlCycle                  GraphController::step: measurement -> signals, Graph::cycle(), u
//   BM_Node/<name>                   Node::evaluate alone on its recorded inputs; share = the node's
//                                    time / the cycle's, in_cycle = its time inside the cycle
//                                    (control_replay.hpp)
//   BM_Baseline_AstromFurutaStep     AstromFurutaController::step (robust(), T = 0.01)
//   BM_Baseline_DenseLdlt            Eigen LDLT factor + solve of N = A^T D1 A + D0 (n x n), A the
//                                    dynamical task at a state of the swing-up, D1 = 1, D0 = 1e-6
//   BM_Baseline_DenseLdltFixed       the same with a fixed-size (compile-time n) matrix
//   BM_Baseline_DenseNormalLdlt      forming N and the right-hand side from dense A, b, then LDLT
//
// Counter allocs = operator new calls per iteration inside the timed loop (must be 0).
// Times: the CPU column is the one to read when other processes share the core.
//
//   taskset -c 0 ./build/bench/bench_control --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Dense>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "control_replay.hpp"
#include "dyadic/control/astrom_furuta.hpp"
#include "dyadic/control/dynamical_constraints.hpp"
#include "dyadic/control/graph.hpp"
#include "dyadic/mechanics/kinematics.hpp"

namespace {

using namespace dyadic;
using bench::allocs;
using bench::set_allocs;

constexpr int kWindow = 200;  // consecutive samples replayed
bench::ControlReplay* R = nullptr;

void BM_Baseline_AstromFurutaStep(benchmark::State& st) {
  const sim::Scenario& sc = R->scenario();
  control::AstromFurutaController af(sc.controller_model(), sc.measurement.dofs, 0.01,
                                     control::AstromFurutaParams::robust());
  std::vector<double> u(sc.model.actuators.size(), 0.0);
  int i = 0;
  const long long a0 = allocs();
  for (auto _ : st) {
    const sim::Measurement& y = R->measurement(i);
    af.step(y.t, y, u);
    benchmark::DoNotOptimize(u.data());
    benchmark::ClobberMemory();
    if (++i == kWindow) i = 0;
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
}

// The dynamical task of the controller graph's Dynamical Constraints node, dense, at a state of the
// swing-up: A (m x n), b (m), D1 = 1, D0 = 1e-6 (regularised so N is SPD whatever the rank of A).
struct DenseTask {
  Eigen::MatrixXd A, N;
  Eigen::VectorXd b, rhs;
  Eigen::VectorXd d0, d1;
};
DenseTask dense_task(bench::ControlReplay& r) {
  const control::DynamicalConstraints* dc = nullptr;
  for (control::Node* n : r.graph().order())
    if (auto* p = dynamic_cast<const control::DynamicalConstraints*>(n)) dc = p;
  if (!dc) throw std::runtime_error("no Dynamical Constraints node in the graph");
  const mechanics::Task& task = dc->task();
  const model::Model& m = r.scenario().controller_model();
  const model::State& state = r.state(kWindow / 2);  // the middle of the window
  mechanics::Kinematics kin(m);
  kin.update(m, state);
  const lsq::Pattern& P = task.pattern();
  std::vector<double> a(P.nnz()), b(P.rows(), 0.0);
  task.fill(state, kin, a, b);
  DenseTask d;
  d.A = Eigen::MatrixXd::Zero(P.rows(), P.cols());
  for (int r = 0; r < P.rows(); ++r)
    for (int e = P.row_start()[r]; e < P.row_start()[r + 1]; ++e) d.A(r, P.col_index()[e]) = a[e];
  d.b = Eigen::Map<Eigen::VectorXd>(b.data(), P.rows());
  d.d1 = Eigen::VectorXd::Ones(P.rows());
  d.d0 = Eigen::VectorXd::Constant(P.cols(), 1e-6);
  d.N = d.A.transpose() * d.d1.asDiagonal() * d.A;
  d.N.diagonal() += d.d0;
  d.rhs = -(d.A.transpose() * d.d1.asDiagonal() * d.b);
  return d;
}

void BM_Baseline_DenseLdlt(benchmark::State& st) {
  const DenseTask d = dense_task(*R);
  const Eigen::Index n = d.N.rows();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  Eigen::VectorXd x(n);
  const long long a0 = allocs();
  for (auto _ : st) {
    ldlt.compute(d.N);
    x = ldlt.solve(d.rhs);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["n"] = double(n);
  st.counters["residual"] = (d.N * x - d.rhs).norm() / d.rhs.norm();
}

template <int Nn>
void BM_Baseline_DenseLdltFixed(benchmark::State& st) {
  const DenseTask d = dense_task(*R);
  if (d.N.rows() != Nn) {
    st.SkipWithError("n differs from the compiled size");
    return;
  }
  const Eigen::Matrix<double, Nn, Nn> N = d.N;
  const Eigen::Matrix<double, Nn, 1> rhs = d.rhs;
  Eigen::LDLT<Eigen::Matrix<double, Nn, Nn>> ldlt;
  Eigen::Matrix<double, Nn, 1> x;
  const long long a0 = allocs();
  for (auto _ : st) {
    ldlt.compute(N);
    x = ldlt.solve(rhs);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["n"] = double(Nn);
}

void BM_Baseline_DenseNormalLdlt(benchmark::State& st) {
  const DenseTask d = dense_task(*R);
  const Eigen::Index n = d.N.rows();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(n);
  Eigen::MatrixXd N(n, n), DA(d.A.rows(), n);
  Eigen::VectorXd rhs(n), x(n);
  const long long a0 = allocs();
  for (auto _ : st) {
    DA.noalias() = d.d1.asDiagonal() * d.A;
    N.noalias() = d.A.transpose() * DA;
    N.diagonal() += d.d0;
    rhs.noalias() = -(DA.transpose() * d.b);
    ldlt.compute(N);
    x = ldlt.solve(rhs);
    benchmark::DoNotOptimize(x.data());
    benchmark::ClobberMemory();
  }
  set_allocs(st, a0);
  st.SetItemsProcessed(st.iterations());
  st.counters["n"] = double(n);
  st.counters["m"] = double(d.A.rows());
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  bench::ControlReplay replay({.scenario = DYADIC_EXAMPLES_DIR "/cartpole/cases/nominal.yaml",
                               .k0 = 0,
                               .window = kWindow,
                               .suffix = "",
                               .premeasure_cycles = 10000});
  R = &replay;
  replay.premeasure();
  {
    const DenseTask d = dense_task(replay);
    std::printf("dynamical task: m = %ld, n = %ld\n\n", long(d.A.rows()), long(d.A.cols()));
  }

  replay.register_benchmarks();
  benchmark::RegisterBenchmark("BM_Baseline_AstromFurutaStep", BM_Baseline_AstromFurutaStep);
  benchmark::RegisterBenchmark("BM_Baseline_DenseLdlt", BM_Baseline_DenseLdlt);
  benchmark::RegisterBenchmark("BM_Baseline_DenseLdltFixed15", BM_Baseline_DenseLdltFixed<15>);
  benchmark::RegisterBenchmark("BM_Baseline_DenseNormalLdlt", BM_Baseline_DenseNormalLdlt);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  R = nullptr;
  return 0;
}
