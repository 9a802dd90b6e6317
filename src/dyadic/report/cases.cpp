#include "dyadic/report/cases.hpp"

#include <filesystem>
#include <stdexcept>

#include <fmt/core.h>

#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/sim/scenario.hpp"

namespace dyadic::report {

sim::Scenario load_case(const std::string& dir, const std::string& file) {
  return control::load_scenario_file((std::filesystem::path(dir) / (file + ".yaml")).string());
}

void set_period(sim::Scenario& sc, double T) {
  sc.sampling_period = T;
  sc.periods = sim::sampling_periods(sc.duration, T);
}

void set_duration(sim::Scenario& sc, double duration) {
  sc.duration = duration;
  sc.periods = sim::sampling_periods(duration, sc.sampling_period);
}

ReportList load_benchmark_list(const std::string& file, const std::string& benchmark) {
  ReportList list = load_report_list(file);
  if (list.benchmark != benchmark)
    throw std::invalid_argument(fmt::format("report {}: {} is the list of benchmark '{}'", benchmark, list.file, list.benchmark));
  return list;
}

void progress(int i, int n, const std::string& name, const std::string& plant, const std::string& text) {
  fmt::print(stderr, "[{:2}/{}] {:<20} {:<7} {}\n", i, n, name, plant, text);
}

}  // namespace dyadic::report
