#include "dyadic/lsq/step_sequence.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <tuple>

namespace dyadic::lsq {

std::vector<Step> natural_sequence(const Pattern& pattern, std::span<const int> perm) {
  ReductionStructure s(pattern, perm);
  std::vector<Step> steps;
  for (int p = 0; p < s.n(); ++p)
    for (int r = 0; r < s.m(); ++r)
      if (s.lead(r) == p) steps.push_back({p, r}), s.apply(steps.back());
  return steps;
}

// Greedy over all admissible steps on J(p, r). Indices are cached and recomputed only for
// candidates whose inputs a step changed: J(p, r) reads rows p and r and the r rows in column p,
// so after step (p0, r0) the candidates in column p0 and in every column row r0 occupies (before
// or after) are stale.
std::vector<Step> cost_index_sequence(const Pattern& pattern, std::span<const int> perm) {
  ReductionStructure s(pattern, perm);
  const int n = s.n(), m = s.m();
  std::vector<std::int64_t> cached(m, 0);
  std::vector<char> stale(m, 1);
  std::vector<Step> steps;
  auto mark_column = [&](int c) {
    if (c < n)  // no step pivots on the last column
      for (int i : s.rows_in_column(c)) stale[i] = 1;
  };
  while (!s.done()) {
    std::tuple<std::int64_t, int, int> best{std::numeric_limits<std::int64_t>::max(), n, m};
    for (int r = 0; r < m; ++r) {
      const int p = s.lead(r);
      if (p >= n) continue;
      if (stale[r]) cached[r] = s.cost_index(p, r), stale[r] = 0;
      best = std::min(best, std::tuple<std::int64_t, int, int>{cached[r], p, r});
    }
    const Step st{std::get<1>(best), std::get<2>(best)};
    for (int c : s.row(n + st.r)) mark_column(c);
    mark_column(st.p);
    s.apply(st);
    for (int c : s.row(n + st.r)) mark_column(c);
    stale[st.r] = 1;
    steps.push_back(st);
  }
  return steps;
}

std::vector<Step> least_fill_sequence(const Pattern& pattern, std::span<const int> perm) {
  // Columns in order as in the natural sequence; within column p the r rows are taken cheapest
  // first. Every row reduced at p inherits the p row as it is then, so the score is the step's own
  // Table 4.1 cost plus the growth of the p row times the rows still waiting in this column.
  ReductionStructure s(pattern, perm);
  std::vector<Step> steps;
  std::vector<int> waiting;
  for (int p = 0; p < s.n(); ++p) {
    waiting.clear();
    for (int r : s.rows_in_column(p))
      if (s.lead(r) == p) waiting.push_back(r);
    std::sort(waiting.begin(), waiting.end());
    while (!waiting.empty()) {
      size_t best = 0;
      std::int64_t best_score = 0;
      for (size_t k = 0; k < waiting.size(); ++k) {
        const FlopCount c = s.cost(p, waiting[k]);
        const std::int64_t growth = (c.add - 1) - c.sub;  // |r row after| - |p row before|
        const std::int64_t score = c.total() + 2 * growth * static_cast<std::int64_t>(waiting.size() - 1);
        if (k == 0 || score < best_score) best = k, best_score = score;
      }
      steps.push_back({p, waiting[best]});
      s.apply(steps.back());
      waiting.erase(waiting.begin() + static_cast<std::ptrdiff_t>(best));
    }
  }
  return steps;
}

}  // namespace dyadic::lsq
