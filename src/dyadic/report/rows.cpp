// The reports' per-run JSON (rows.hpp).
#include "dyadic/report/rows.hpp"

#include <string>
#include <vector>

namespace dyadic::report {

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json run_fields(const sim::RunSummary& r) {
  json j;
  sim::add_ending(r, j);
  j["t_end"] = r.t_end;
  j["wall_time"] = r.wall_seconds;
  j["max_abs_u_demanded"] = r.max_abs_u_demanded;
  j["max_abs_u_applied"] = r.max_abs_u_applied;
  return j;
}

json groups(const sim::ReportInfo& info) {
  if (info.groups.empty()) return nullptr;
  std::vector<std::string> g{info.group};
  g.insert(g.end(), info.groups.begin(), info.groups.end());
  return g;
}

}  // namespace dyadic::report
