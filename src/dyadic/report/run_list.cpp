// Reading a report list (run_list.hpp) with the model loaders' checked YAML fields.
#include "dyadic/report/run_list.hpp"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include "dyadic/model/load_model.hpp"
#include "dyadic/model/yaml_fields.hpp"

namespace dyadic::report {

namespace {

namespace yaml = model::yaml;

const std::vector<std::string> kTopKeys = {"benchmark", "runs"};
const std::vector<std::string> kRunKeys = {"name", "scenario", "plant", "controller", "report"};

ReportList read(const YAML::Node& root, const std::string& filename) {
  const yaml::Reader r(filename, "report list");
  if (root.IsNull()) r.fail(1, "report list", "the file is empty (expected a map with benchmark, runs)");
  const yaml::Field top_field{root, "", yaml::line_of(root, 1)};
  const yaml::Map top(r, top_field, "a report list", kTopKeys);
  ReportList list;
  list.file = filename;
  list.benchmark = r.name(top.required("benchmark"));
  for (const yaml::Field& item : r.list(top.required("runs"))) {
    const yaml::Map m(r, item, "a run", kRunKeys);
    ReportRun run;
    run.line = item.line;
    const yaml::Field name = m.required("name");
    run.name = r.name(name);
    for (const ReportRun& other : list.runs)
      if (other.name == run.name) r.fail(name, fmt::format("duplicate run name (first given at line {})", other.line));
    run.scenario = run.name;
    if (auto v = m.optional("scenario")) run.scenario = r.name(*v);
    if (auto v = m.optional("plant")) {
      run.plant = r.text(*v);
      if (run.plant != "native" && run.plant != "mujoco")
        r.fail(*v, fmt::format("expected native or mujoco, got {}", yaml::quote(run.plant)));
    }
    if (auto v = m.optional("controller")) run.controller = r.name(*v);
    if (auto v = m.optional("report")) run.report = sim::read_report_info(r, *v);
    list.runs.push_back(std::move(run));
  }
  return list;
}

}  // namespace

ReportList load_report_list_string(const std::string& text, const std::string& filename) {
  const YAML::Node root = yaml::parse_document(text, filename, "report list");
  return yaml::with_errors(filename, "report list", [&] { return read(root, filename); });
}

ReportList load_report_list(const std::string& path) { return load_report_list_string(yaml::read_file(path), path); }

const sim::ReportInfo& report_info(const ReportList& list, const ReportRun& run, const sim::Scenario& scenario) {
  if (run.report) return *run.report;
  if (scenario.report) return *scenario.report;
  throw model::ModelError(list.file, run.line, "runs",
                          fmt::format("run {}: neither the run nor its case file {} has a report: block",
                                      yaml::quote(run.name), yaml::quote(scenario.file)));
}

}  // namespace dyadic::report
