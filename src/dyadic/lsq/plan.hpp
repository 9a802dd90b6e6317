// Symbolic analysis of a Pattern -> Plan: column order, step sequence, the sparse program of
// 4.3.4 (value layout, step and group index arrays, back substitution), flop counts by kind and
// parallel stages. A Plan is immutable and depends on the pattern only; values come per solve.
#pragma once

#include <string>
#include <vector>

#include "dyadic/lsq/column_order.hpp"
#include "dyadic/lsq/flops.hpp"
#include "dyadic/lsq/problem.hpp"
#include "dyadic/lsq/reduction_structure.hpp"

namespace dyadic::lsq {

/// Step-sequence strategies. natural = the thesis' "normal", thesis = its "optimized" (greedy on
/// the cost index (4.55)), best = ours: the cheapest of several column orders (natural, COLAMD,
/// AMD) combined with several sequence rules (natural, least fill within columns, and the cost
/// index for n <= 200).
enum class Strategy { natural, thesis, best };
enum class SequenceRule { natural, cost_index, least_fill };

const char* to_string(Strategy s);
const char* to_string(SequenceRule s);
/// Parses "natural" | "normal" | "thesis" | "optimized" | "best"; throws std::invalid_argument.
Strategy parse_strategy(const std::string& name);

/// A run of consecutive slots updated together: p_slot + k, r_slot + k for k < len ((4.63), (4.64)).
struct Group {
  int p_slot, r_slot, len;
};

struct Plan {
  int n = 0, m = 0;
  Strategy strategy = Strategy::best;
  ColumnOrder order = ColumnOrder::natural;
  SequenceRule rule = SequenceRule::natural;
  std::vector<int> perm;    ///< perm[k] = original unknown at column k (n)
  std::vector<Step> steps;  ///< reduction steps in execution order; p in permuted columns

  // Value array B~* (4.61): every entry of B that is non-zero at some step, row-wise; the unit
  // diagonal of U is not stored (Remark 4.6). Rows 0..n-1 are the p rows (permuted order),
  // rows n..n+m-1 the rows of A.
  int num_slots = 0;
  std::vector<int> row_start;  ///< n + m + 1 offsets into the value array
  std::vector<int> slot_col;   ///< column of every slot (n = last column)
  std::vector<int> a_slot;     ///< slot of each pattern entry of A (nnz)
  std::vector<int> a_row_start;  ///< CSR row starts of A's values (m + 1), for the epsilon rule
  std::vector<int> b_slot;     ///< slot of b_i (m), -1 if structurally zero
  std::vector<int> zd_slot;    ///< slot of -z_d of p row k (n, permuted), -1 if none
  std::vector<int> last_slot;  ///< slot of the last column of every row (n + m), -1 if none

  // Program: per step the slot of b_rp (the i_rp of 4.3.4) and its groups. Groups
  // [group_start[2s], group_start[2s+1]) are the columns of the p row right of p: both rows are
  // updated there ((4.37) and (4.38) fused, see dense_reduction_step). Groups up to
  // group_start[2s+2] are the columns of the r row alone, where the p row is filled (4.38).
  std::vector<int> step_rp;
  std::vector<int> group_start;
  std::vector<Group> groups;
  // The same program as the interpreter runs it (sparse_solve.cpp): per step {step_rp, p, n + r,
  // n_both, n_r_fill, n_p_fill}, then that many (p_slot, r_slot) pairs of each kind: both rows
  // updated ((4.37), (4.38) fused), the r row filled there (b_rj was 0), the p row filled (4.38).
  // Every slot's first write is known, so no slot needs zeroing before a solve.
  std::vector<int> program;

  // Cost. `reduction` sums Table 4.1 over the steps; `back_substitution` is one x and one - per
  // off-diagonal entry of U (4.30); `objective` the evaluation of (4.29).
  FlopCount reduction, back_substitution, objective;
  FlopCount total() const { return reduction + back_substitution; }  ///< as Tables 6.17/6.18 count
  /// What the interpreter executes per solve (reduction + back substitution), with (4.38) in the
  /// fused form: one x more per column of the p row, one + less per column of the r row alone.
  FlopCount executed;
  FlopCount dense;  ///< dense dyadic reduction + back substitution (Remark 4.4)
  FlopCount gauss;  ///< Gaussian elimination as counted in Tables 6.17/6.18 (n^3)

  // Structure.
  int nnz_a = 0;        ///< entries of A in the pattern
  int u_nnz = 0;        ///< off-diagonal entries of U (last column excluded)
  int fill = 0;         ///< slots that are structural zeros of B initially
  std::vector<int> step_stage;  ///< parallel stage of each step (0-based), Example 4.8
  int stages = 0;               ///< critical path length in steps
  FlopCount critical_path;      ///< Table 4.1 cost along the costliest chain of dependent steps

  // The tail (resolve_tail, docs/solver.md "Re-solving the tail"): `changes` marks the rows of B a
  // re-solve may change (the p rows, permuted, then the r rows; empty = none); the steps from
  // tail_step on are those that depend on them (tail.hpp), and the program runs them last, from
  // offset tail_program. A solve keeps the tail rows as they are before the first tail step.
  std::vector<char> changes;
  int tail_step = 0, tail_program = 0;
  std::vector<int> tail_rows;    ///< rows of B marked or on a tail step (sorted)
  std::vector<int> tail_r;       ///< the rows of A among them (their thresholds)
  std::vector<int> tail_ranges;  ///< their slots written before the tail, [begin, end) pairs
  int tail_slots = 0;            ///< slots in tail_ranges
  std::vector<int> reload_p;     ///< marked p rows (permuted): a re-solve loads their D0, z_d
  std::vector<int> reload_r;     ///< marked rows of A: a re-solve loads their entries, b, D1
  FlopCount tail;                ///< Table 4.1 cost of the tail steps plus the back substitution
};

struct AnalyzeOptions {
  Strategy strategy = Strategy::best;
  /// What a re-solve may change (resolve_tail): unknowns whose D0 or z_d, and rows of A whose
  /// entries, b or D1 may differ from the solve before it. `best` then also tries COLAMD with
  /// their columns last (CCOLAMD) and weighs every candidate by one solve plus one re-solve.
  std::vector<int> tail_unknowns = {}, tail_rows = {};
};

/// Symbolic analysis: pattern only, no values.
Plan analyze(const Pattern& pattern, const AnalyzeOptions& options = {});

/// Builds the plan for a given column order and step sequence (for tests and worked examples).
/// Throws std::invalid_argument if the sequence is not a complete, admissible reduction.
/// `changes` (n + m flags, Plan::changes) makes a tail; the steps must then have it last
/// (head_then_tail), else std::invalid_argument.
Plan plan_from_sequence(const Pattern& pattern, std::vector<int> perm, std::vector<Step> steps, std::vector<char> changes = {});

/// Table 4.1 cost of a step sequence without building its program.
FlopCount sequence_cost(const Pattern& pattern, const std::vector<int>& perm, const std::vector<Step>& steps);

/// Parallel stages of a sequence: a step waits for the previous steps on its p row and its r row.
/// Returns the stage (0-based) of each step.
std::vector<int> parallel_stages(int n, const std::vector<Step>& steps);

/// The same steps ordered by parallel stage (stable within a stage). A step keeps its place
/// relative to the steps on its p row and on its r row, so every step sees the same values and the
/// reduction is the same bit for bit; neighbouring steps are mostly independent, so their (4.36)
/// divisions and row updates can overlap in the processor instead of waiting for each other.
std::vector<Step> in_stage_order(int n, const std::vector<Step>& steps);

}  // namespace dyadic::lsq
