#include "fixtures.hpp"

#include "problems.hpp"

namespace dyadic::testing {

std::vector<NamedPattern> task_fixtures() {
  std::vector<NamedPattern> out;
  const int sizes[][2] = {{8, 8}, {15, 14}, {55, 56}, {55, 42}, {107, 97}};
  for (auto [n, m] : sizes)
    out.push_back({"task_" + std::to_string(n) + "x" + std::to_string(m), banded_pattern(n, m, 4, 1000 + n + m)});
  return out;
}

std::vector<NamedPattern> chain_fixtures() {
  std::vector<NamedPattern> out;
  for (int bodies : {10, 30, 100, 300, 1000}) out.push_back({"chain_" + std::to_string(bodies), chain_pattern(bodies)});
  return out;
}

std::vector<NamedPattern> random_fixtures() {
  std::vector<NamedPattern> out;
  const int sizes[][2] = {{12, 12}, {10, 25}, {30, 12}};
  for (auto [n, m] : sizes)
    out.push_back({"random_" + std::to_string(n) + "x" + std::to_string(m), random_pattern(n, m, 0.2, 7 * n + m)});
  return out;
}

std::vector<NamedPattern> codegen_fixtures() {
  std::vector<NamedPattern> out = task_fixtures();
  for (auto& p : chain_fixtures())
    if (p.pattern.cols() <= 7 * 100) out.push_back(std::move(p));
  for (auto& p : random_fixtures()) out.push_back(std::move(p));
  return out;
}

}  // namespace dyadic::testing
