#include "dyadic/lsq/tail.hpp"

#include "dyadic/lsq/plan.hpp"

namespace dyadic::lsq {

std::vector<char> tail_steps(int n, const std::vector<Step>& steps, std::vector<char> changes) {
  std::vector<char> tail(steps.size(), 0);
  for (size_t k = 0; k < steps.size(); ++k) {
    const int p = steps[k].p, r = n + steps[k].r;
    if (r >= static_cast<int>(changes.size())) changes.resize(r + 1, 0);
    if (changes[p] || changes[r]) tail[k] = changes[p] = changes[r] = 1;
  }
  return tail;
}

std::vector<Step> head_then_tail(int n, const std::vector<Step>& steps, const std::vector<char>& tail) {
  std::vector<Step> head, rest;
  for (size_t k = 0; k < steps.size(); ++k) (tail[k] ? rest : head).push_back(steps[k]);
  std::vector<Step> out = in_stage_order(n, head);
  const std::vector<Step> t = in_stage_order(n, rest);
  out.insert(out.end(), t.begin(), t.end());
  return out;
}

}  // namespace dyadic::lsq
