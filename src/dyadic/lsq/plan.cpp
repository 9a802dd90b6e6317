#include "dyadic/lsq/plan.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "dyadic/lsq/step_sequence.hpp"
#include "dyadic/lsq/tail.hpp"

namespace dyadic::lsq {

const char* to_string(Strategy s) {
  switch (s) {
    case Strategy::natural: return "natural";
    case Strategy::thesis: return "thesis";
    case Strategy::best: return "best";
  }
  return "?";
}

const char* to_string(SequenceRule s) {
  switch (s) {
    case SequenceRule::natural: return "natural";
    case SequenceRule::cost_index: return "cost-index";
    case SequenceRule::least_fill: return "least-fill";
  }
  return "?";
}

Strategy parse_strategy(const std::string& name) {
  if (name == "natural" || name == "normal") return Strategy::natural;
  if (name == "thesis" || name == "optimized") return Strategy::thesis;
  if (name == "best") return Strategy::best;
  throw std::invalid_argument("unknown order '" + name + "' (expected natural, thesis or best)");
}

namespace {

std::vector<Step> make_sequence(const Pattern& pattern, const std::vector<int>& perm, SequenceRule rule) {
  switch (rule) {
    case SequenceRule::natural: return natural_sequence(pattern, perm);
    case SequenceRule::cost_index: return cost_index_sequence(pattern, perm);
    case SequenceRule::least_fill: return least_fill_sequence(pattern, perm);
  }
  return {};
}

// Slot of column c in row i of the layout (binary search over the row's sorted slot columns).
int slot_of(const Plan& plan, int i, int c) {
  auto first = plan.slot_col.begin() + plan.row_start[i], last = plan.slot_col.begin() + plan.row_start[i + 1];
  auto it = std::lower_bound(first, last, c);
  if (it == last || *it != c) throw std::logic_error("plan: missing slot");
  return static_cast<int>(it - plan.slot_col.begin());
}

// Appends (p_slot, r_slot) pairs as runs of consecutive slots ((4.63)-(4.64)).
void push_pair(std::vector<Group>& groups, int first_group, int ps, int rs) {
  if (static_cast<int>(groups.size()) > first_group) {
    Group& g = groups.back();
    if (g.p_slot + g.len == ps && g.r_slot + g.len == rs) {
      ++g.len;
      return;
    }
  }
  groups.push_back({ps, rs, 1});
}

// Table 4.1 cost of the reduction plus the back substitution over the resulting U: what a
// candidate (column order, sequence) costs per solve; with `tail` flags (tail_steps) plus what a
// re-solve of that tail costs (its steps and the back substitution again).
std::int64_t candidate_cost(const Pattern& pattern, const std::vector<int>& perm, const std::vector<Step>& steps,
                            const std::vector<char>& tail = {}) {
  ReductionStructure s(pattern, perm);
  std::int64_t cost = 0, back = 0;
  for (size_t k = 0; k < steps.size(); ++k) {
    const std::int64_t c = s.apply(steps[k]).total();
    cost += tail.empty() || !tail[k] ? c : 2 * c;
  }
  for (int k = 0; k < s.n(); ++k) back += 2 * (static_cast<std::int64_t>(s.row(k).size()) - 1 - (s.row(k).back() == s.n()));
  return cost + (tail.empty() ? back : 2 * back);
}

}  // namespace

std::vector<int> parallel_stages(int n, const std::vector<Step>& steps) {
  std::vector<int> ready;  // per row of B: stage after its last step
  std::vector<int> stage(steps.size());
  int rows = n;
  for (const Step& s : steps) rows = std::max(rows, n + s.r + 1);
  ready.assign(rows, 0);
  for (size_t k = 0; k < steps.size(); ++k) {
    const int p = steps[k].p, r = n + steps[k].r;
    stage[k] = std::max(ready[p], ready[r]);
    ready[p] = ready[r] = stage[k] + 1;
  }
  return stage;
}

std::vector<Step> in_stage_order(int n, const std::vector<Step>& steps) {
  const std::vector<int> stage = parallel_stages(n, steps);
  std::vector<int> order(steps.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return stage[a] < stage[b]; });
  std::vector<Step> out;
  for (int k : order) out.push_back(steps[k]);
  return out;
}

FlopCount sequence_cost(const Pattern& pattern, const std::vector<int>& perm, const std::vector<Step>& steps) {
  ReductionStructure s(pattern, perm);
  FlopCount f;
  for (const Step& st : steps) f += s.apply(st);
  return f;
}

Plan plan_from_sequence(const Pattern& pattern, std::vector<int> perm, std::vector<Step> steps, std::vector<char> changes) {
  Plan plan;
  const int n = pattern.cols(), m = pattern.rows();
  plan.n = n;
  plan.m = m;
  if (perm.empty())
    for (int k = 0; k < n; ++k) perm.push_back(k);
  plan.perm = std::move(perm);
  plan.steps = std::move(steps);
  plan.nnz_a = pattern.nnz();

  // Pass 1: the union over all steps of every row's structure gives the value layout.
  std::vector<std::vector<int>> ever(n + m);
  ReductionStructure s(pattern, plan.perm);
  int initial = 0;  // entries of B off the unit diagonal before any step
  for (int i = 0; i < n + m; ++i) ever[i] = s.row(i), initial += static_cast<int>(s.row(i).size()) - (i < n ? 1 : 0);
  FlopCount red;
  for (const Step& st : plan.steps) {
    if (st.r < 0 || st.r >= m || st.p < 0 || st.p >= n || s.lead(st.r) != st.p)
      throw std::invalid_argument("step (" + std::to_string(st.p + 1) + ", " + std::to_string(n + st.r + 1) +
                                  ") is not admissible: the r row does not lead in column p");
    red += s.apply(st);
    for (int i : {st.p, n + st.r}) {
      std::vector<int> merged;
      std::set_union(ever[i].begin(), ever[i].end(), s.row(i).begin(), s.row(i).end(), std::back_inserter(merged));
      ever[i] = std::move(merged);
    }
  }
  if (!s.done()) throw std::invalid_argument("step sequence leaves non-zeros below the diagonal");
  plan.reduction = red;
  std::vector<char> in_tail(plan.steps.size(), 0);
  plan.tail_step = static_cast<int>(plan.steps.size());
  if (!changes.empty()) {
    if (static_cast<int>(changes.size()) != n + m) throw std::invalid_argument("plan: tail flags for n + m rows expected");
    in_tail = tail_steps(n, plan.steps, changes);
    plan.tail_step = static_cast<int>(std::find(in_tail.begin(), in_tail.end(), 1) - in_tail.begin());
    if (std::find(in_tail.begin() + plan.tail_step, in_tail.end(), 0) != in_tail.end())
      throw std::invalid_argument("plan: a step that does not depend on the tail rows follows the tail (head_then_tail)");
  }

  plan.row_start.assign(n + m + 1, 0);
  for (int i = 0; i < n + m; ++i) {
    auto& cols = ever[i];
    if (i < n) cols.erase(std::find(cols.begin(), cols.end(), i));  // unit diagonal not stored
    plan.row_start[i + 1] = plan.row_start[i] + static_cast<int>(cols.size());
    plan.slot_col.insert(plan.slot_col.end(), cols.begin(), cols.end());
  }
  plan.num_slots = plan.row_start.back();
  plan.fill = plan.num_slots - initial;

  std::vector<int> inv(n);
  for (int k = 0; k < n; ++k) inv[plan.perm[k]] = k;
  plan.a_slot.resize(pattern.nnz());
  plan.a_row_start.assign(pattern.row_start().begin(), pattern.row_start().end());
  for (int i = 0; i < m; ++i)
    for (int e = pattern.row_start()[i]; e < pattern.row_start()[i + 1]; ++e)
      plan.a_slot[e] = slot_of(plan, n + i, inv[pattern.col_index()[e]]);
  plan.last_slot.assign(n + m, -1);
  for (int i = 0; i < n + m; ++i)
    if (plan.row_start[i + 1] > plan.row_start[i] && plan.slot_col[plan.row_start[i + 1] - 1] == n)
      plan.last_slot[i] = plan.row_start[i + 1] - 1;
  plan.b_slot.assign(m, -1);
  for (int i = 0; i < m; ++i)
    if (pattern.b_nonzero()[i]) plan.b_slot[i] = plan.last_slot[n + i];
  plan.zd_slot.assign(n, -1);
  for (int k = 0; k < n; ++k)
    if (pattern.zd_nonzero()[plan.perm[k]]) plan.zd_slot[k] = plan.last_slot[k];

  // Pass 2: replay and emit the index arrays of each step; on the way, the costliest chain of
  // dependent steps (the recursion of the stages, weighted by each step's Table 4.1 cost).
  ReductionStructure r2(pattern, plan.perm);
  std::vector<FlopCount> chain(n + m);
  plan.group_start.push_back(0);
  std::vector<int> p_cols, r_only;
  std::vector<char> live(plan.num_slots, 0);  // slot written (loaded or filled) so far
  for (int e : plan.a_slot) live[e] = 1;
  for (int e : plan.b_slot)
    if (e >= 0) live[e] = 1;
  for (int e : plan.zd_slot)
    if (e >= 0) live[e] = 1;
  std::vector<int> both, r_fill, p_fill;
  std::vector<char> live_at_tail;  // the slots written before the first tail step
  plan.tail_program = -1;
  for (size_t k = 0; k < plan.steps.size(); ++k) {
    const Step& st = plan.steps[k];
    const int p = st.p, r = n + st.r;
    if (static_cast<int>(k) == plan.tail_step) plan.tail_program = static_cast<int>(plan.program.size()), live_at_tail = live;
    plan.step_rp.push_back(slot_of(plan, r, p));
    const int g_p = static_cast<int>(plan.groups.size());
    p_cols.clear(), both.clear(), r_fill.clear(), p_fill.clear();
    for (int c : r2.row(p))
      if (c > p) {
        const int ps = slot_of(plan, p, c), rs = slot_of(plan, r, c);
        if (!live[ps]) throw std::logic_error("plan: p row entry read before written");
        p_cols.push_back(c), push_pair(plan.groups, g_p, ps, rs);
        auto& kind = live[rs] ? both : r_fill;
        kind.push_back(ps), kind.push_back(rs), live[rs] = 1;
      }
    plan.group_start.push_back(static_cast<int>(plan.groups.size()));
    const FlopCount c = r2.apply(st);
    if (in_tail[k]) plan.tail += c;
    const FlopCount& before = chain[p].total() >= chain[r].total() ? chain[p] : chain[r];
    chain[p] = chain[r] = before + c;
    const int g_r = static_cast<int>(plan.groups.size());
    r_only.clear();  // columns of the r row where the p row is filled
    std::set_difference(r2.row(r).begin(), r2.row(r).end(), p_cols.begin(), p_cols.end(), std::back_inserter(r_only));
    for (int c : r_only) {
      const int ps = slot_of(plan, p, c), rs = slot_of(plan, r, c);
      push_pair(plan.groups, g_r, ps, rs);
      p_fill.push_back(ps), p_fill.push_back(rs), live[ps] = 1;
    }
    plan.group_start.push_back(static_cast<int>(plan.groups.size()));
    const int head[] = {plan.step_rp.back(), p, r, static_cast<int>(both.size() / 2), static_cast<int>(r_fill.size() / 2),
                        static_cast<int>(p_fill.size() / 2)};
    plan.program.insert(plan.program.end(), std::begin(head), std::end(head));
    for (const auto* kind : {&both, &r_fill, &p_fill}) plan.program.insert(plan.program.end(), kind->begin(), kind->end());
    const std::int64_t vp = static_cast<std::int64_t>(p_cols.size()), vr = static_cast<std::int64_t>(r_only.size());
    plan.executed += FlopCount{1 + vp, vp, 3 + 3 * vp + vr, 2};
  }

  for (int k = 0; k < n; ++k)
    for (int e = plan.row_start[k]; e < plan.row_start[k + 1]; ++e)
      if (plan.slot_col[e] < n) ++plan.u_nnz;
  plan.back_substitution = {0, plan.u_nnz, plan.u_nnz, 0};
  plan.executed += plan.back_substitution;
  if (plan.tail_program < 0) plan.tail_program = static_cast<int>(plan.program.size()), live_at_tail = live;
  if (!changes.empty()) {
    plan.tail += plan.back_substitution;
    plan.changes = changes;
    std::vector<char> row = changes;
    for (size_t k = plan.tail_step; k < plan.steps.size(); ++k) row[plan.steps[k].p] = row[n + plan.steps[k].r] = 1;
    // The checkpoint keeps only the slots written before the tail: the others are written first
    // by a tail step (or are fill of a spent row, never read).
    for (int i = 0; i < n + m; ++i) {
      if (!row[i]) continue;
      plan.tail_rows.push_back(i);
      if (i >= n) plan.tail_r.push_back(i - n);
      for (int e = plan.row_start[i]; e < plan.row_start[i + 1]; ++e) {
        if (!live_at_tail[e]) continue;
        if (!plan.tail_ranges.empty() && plan.tail_ranges.back() == e)
          ++plan.tail_ranges.back();
        else
          plan.tail_ranges.push_back(e), plan.tail_ranges.push_back(e + 1);
        ++plan.tail_slots;
      }
    }
    for (int i = 0; i < n; ++i)
      if (changes[i]) plan.reload_p.push_back(i);
    for (int i = 0; i < m; ++i)
      if (changes[n + i]) plan.reload_r.push_back(i);
  }
  int with_residual = 0;
  for (int i = n; i < n + m; ++i) with_residual += plan.last_slot[i] >= 0;
  plan.objective = {std::max(with_residual - 1, 0), 0, 2 * with_residual + 1, 0};
  plan.dense = dense_reduction_cost(n, m);
  plan.gauss = gauss_cost(n);

  plan.step_stage = parallel_stages(n, plan.steps);
  plan.stages = plan.steps.empty() ? 0 : *std::max_element(plan.step_stage.begin(), plan.step_stage.end()) + 1;
  for (const FlopCount& c : chain)
    if (c.total() > plan.critical_path.total()) plan.critical_path = c;
  return plan;
}

Plan analyze(const Pattern& pattern, const AnalyzeOptions& options) {
  constexpr int kCostIndexLimit = 200;
  const int n = pattern.cols(), m = pattern.rows();
  const bool has_tail = !options.tail_unknowns.empty() || !options.tail_rows.empty();
  // The columns a tail touches: the marked unknowns and every column of the marked rows.
  std::vector<int> late = options.tail_unknowns;
  for (int r : options.tail_rows) {
    if (r < 0 || r >= m) throw std::invalid_argument("analyze: tail row out of range");
    for (int e = pattern.row_start()[r]; e < pattern.row_start()[r + 1]; ++e) late.push_back(pattern.col_index()[e]);
  }
  for (int c : options.tail_unknowns)
    if (c < 0 || c >= n) throw std::invalid_argument("analyze: tail unknown out of range");
  std::vector<std::pair<ColumnOrder, SequenceRule>> candidates;
  switch (options.strategy) {
    case Strategy::natural: candidates = {{ColumnOrder::natural, SequenceRule::natural}}; break;
    case Strategy::thesis: candidates = {{ColumnOrder::natural, SequenceRule::cost_index}}; break;
    case Strategy::best:
      // The cost-index greedy is quadratic in the problem size and rarely wins on large
      // problems (docs/solver.md); it is tried on small ones only.
      for (ColumnOrder o : {ColumnOrder::natural, ColumnOrder::colamd, ColumnOrder::amd, ColumnOrder::ccolamd}) {
        if (o == ColumnOrder::ccolamd && !has_tail) continue;
        candidates.emplace_back(o, SequenceRule::natural);
        candidates.emplace_back(o, SequenceRule::least_fill);
        if (pattern.cols() <= kCostIndexLimit) candidates.emplace_back(o, SequenceRule::cost_index);
      }
      break;
  }
  // Per candidate the rows of B marked for the tail (the p rows in its column order).
  auto changes_for = [&](const std::vector<int>& perm) {
    std::vector<char> changes;
    if (!has_tail) return changes;
    changes.assign(n + m, 0);
    std::vector<int> inv(n);
    for (int k = 0; k < n; ++k) inv[perm[k]] = k;
    for (int c : options.tail_unknowns) changes[inv[c]] = 1;
    for (int r : options.tail_rows) changes[n + r] = 1;
    return changes;
  };
  std::int64_t best_cost = -1;
  std::vector<int> best_perm;
  std::vector<Step> best_steps;
  std::pair<ColumnOrder, SequenceRule> best_choice{};
  for (auto [order, rule] : candidates) {
    std::vector<int> perm = column_order(pattern, order, late);
    std::vector<Step> steps = make_sequence(pattern, perm, rule);
    const std::vector<char> changes = changes_for(perm);
    const std::int64_t cost = candidate_cost(pattern, perm, steps, has_tail ? tail_steps(n, steps, changes) : std::vector<char>{});
    if (best_cost < 0 || cost < best_cost) {
      best_cost = cost;
      best_perm = std::move(perm);
      best_steps = std::move(steps);
      best_choice = {order, rule};
    }
  }
  std::vector<char> changes = changes_for(best_perm);
  std::vector<Step> steps = has_tail ? head_then_tail(n, best_steps, tail_steps(n, best_steps, changes)) : in_stage_order(n, best_steps);
  Plan plan = plan_from_sequence(pattern, std::move(best_perm), std::move(steps), std::move(changes));
  plan.strategy = options.strategy;
  plan.order = best_choice.first;
  plan.rule = best_choice.second;
  return plan;
}

}  // namespace dyadic::lsq
