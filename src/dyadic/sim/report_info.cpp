// Reading a `report:` block (report_info.hpp) with the loaders' checked YAML fields.
#include "dyadic/sim/report_info.hpp"

#include <fmt/format.h>

namespace dyadic::sim {

namespace {

using model::yaml::Field;
using model::yaml::Map;
using model::yaml::quote;

const std::vector<std::string> kReportKeys = {"title", "group", "groups", "start", "thesis", "thesis_outcome",
                                              "figures", "thesis_numbers", "tolerance", "note"};

}  // namespace

const std::vector<std::string> kReportQuantities = {"tries", "peak_force"};

ReportInfo read_report_info(const model::yaml::Reader& r, const Field& f) {
  const Map m(r, f, "a report block", kReportKeys);
  const auto string = [&](const Field& v) {
    if (!v.node.IsScalar()) r.fail(v, fmt::format("expected a string, got {}", model::yaml::type_name(v.node)));
    return v.node.Scalar();
  };
  ReportInfo info;
  info.title = string(m.required("title"));
  if (auto v = m.optional("group")) info.group = r.name(*v);
  if (auto v = m.optional("groups"))
    for (const Field& g : r.list(*v)) info.groups.push_back(r.name(g));
  if (auto v = m.optional("start")) info.start = string(*v);
  if (auto v = m.optional("thesis")) info.thesis = string(*v);
  if (auto v = m.optional("thesis_outcome")) {
    const std::string o = r.text(*v);
    if (o != "success" && o != "failure") r.fail(*v, fmt::format("expected success or failure, got {}", quote(o)));
    info.thesis_succeeds = o == "success";
  }
  if (auto v = m.optional("figures")) info.figures = string(*v);
  std::vector<std::string> stated;
  if (auto v = m.optional("thesis_numbers")) {
    const Map nm(r, *v, "the thesis' numbers", kReportQuantities, "quantity");
    for (const std::string& k : nm.keys()) info.thesis_numbers.emplace_back(k, r.number(*nm.optional(k))), stated.push_back(k);
  }
  if (auto v = m.optional("tolerance")) {
    if (stated.empty()) r.fail(*v, "a tolerance needs thesis_numbers to apply to");
    const Map tm(r, *v, "the tolerances (of thesis_numbers)", stated, "quantity");
    for (const std::string& k : tm.keys()) info.tolerance.emplace_back(k, r.nonnegative(*tm.optional(k)));
  }
  if (auto v = m.optional("note")) info.note = string(*v);
  return info;
}

}  // namespace dyadic::sim
