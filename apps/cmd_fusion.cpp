// `dyadic fusion SCENARIO`: the fusion experiment of case 8 (src/dyadic/report/cartpole_fusion.hpp)
// — why the sensor fusion (6.6) helps or hurts under the noise (6.17): per variant of p and noise
// seed, the pole's rate error and its parts (noise, the prediction's inconsistency, the estimate's
// state error, the model error, the fits), as JSON.
#include <algorithm>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "dyadic/control/scenario_controllers.hpp"
#include "dyadic/report/cartpole_fusion.hpp"
#include "run_output.hpp"

namespace dyadic::app {

Command add_fusion_command(CLI::App& app) {
  struct Opts {
    std::string scenario, out;
    long long first = 1;
    int seeds = 20, jobs = 1;
    std::vector<double> sigma_a;
    long long tune_first = 0;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* cmd = app.add_subcommand("fusion", "why the sensor fusion (6.6) of a noisy cart-pole case helps or hurts");
  cmd->footer(
      "dyadic fusion examples/cartpole/cases/case8.yaml --seeds 20 runs the scenario's hierarchical controller with\n"
      "p = 1, p = 0.4, 0.4 on the positions only, 0.4 on the rates only and p = 0.4 extrapolating with the true\n"
      "acceleration, over noise seeds FIRST..FIRST+N-1, and prints per variant the seeds with >= 99 % of the last\n"
      "5 s within +-10 deg and the medians of the pole's rate error and its parts (rms over t >= 5 s, rad/s):\n"
      "noise p n, prediction dt (a^ - a) = inconsistency + state error + model error, and the fits' change\n"
      "(src/dyadic/report/cartpole_fusion.hpp; docs/cartpole.md, \"Case 8 over 20 seeds\").");
  cmd->add_option("SCENARIO", o->scenario, "a cartpole_hierarchical scenario with measurement noise (its fusion is replaced)")->required();
  cmd->add_option("--first", o->first, "the first noise seed (default 1)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seeds", o->seeds, "how many seeds (default 20)")->check(CLI::Range(1, 10000));
  cmd->add_option("--jobs", o->jobs, "threads (default 1)")->check(CLI::Range(1, 64));
  cmd->add_option("--steady-state", o->sigma_a,
                  "also the steady-state Kalman gain for the scenario's noise and these acceleration errors, one per measured dof")
      ->delimiter(',')
      ->type_name("A,..");
  cmd->add_option("--tune-steady-state", o->tune_first,
                  "also the steady-state gain with sigma_a tuned on 20 seeds from this one (e.g. 1001; not the measured ones)")
      ->check(CLI::PositiveNumber)
      ->excludes("--steady-state");
  cmd->add_option("--out", o->out, "write the JSON here instead of stdout")->type_name("FILE");
  return {cmd, [o] {
            const sim::Scenario base = control::load_scenario_file(o->scenario);
            const auto& m = base.measurement;
            if (std::none_of(m.sigma_q.begin(), m.sigma_q.end(), [](double s) { return s > 0; }) &&
                std::none_of(m.sigma_qdot.begin(), m.sigma_qdot.end(), [](double s) { return s > 0; }))
              throw std::invalid_argument("fusion: " + o->scenario + " has no measurement noise (measurement: noise:)");
            namespace rc = report::cartpole;
            std::vector<rc::FusionVariant> variants = rc::fusion_variants();
            nlohmann::ordered_json j = {{"scenario", o->scenario}};
            std::vector<double> sigma_a = o->sigma_a;
            if (!sigma_a.empty() && sigma_a.size() != base.measurement.dofs.size())
              throw std::invalid_argument(fmt::format("fusion: --steady-state needs {} values (one per measured dof)", base.measurement.dofs.size()));
            if (o->tune_first > 0) {
              const auto history = rc::tune_steady_state(base, static_cast<std::uint64_t>(o->tune_first), 20, 0, o->jobs);
              j["tuning"] = {{"first_seed", o->tune_first}, {"seeds", 20}, {"sigma_a", history.back()}};
              sigma_a = history.back();
            }
            if (!sigma_a.empty()) variants.push_back({"steady state", 1.0, 1.0, false, sigma_a});
            j["variants"] = rc::fusion_experiment(base, variants, static_cast<std::uint64_t>(o->first), o->seeds, o->jobs);
            print_or_write_json(j, o->out);
            return 0;
          }};
}

}  // namespace dyadic::app
