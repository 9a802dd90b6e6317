// The fusion experiment of case 8 (cartpole_fusion.hpp).
#include "dyadic/report/cartpole_fusion.hpp"

#include <algorithm>
#include <any>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "dyadic/control/cartpole_controller.hpp"
#include "dyadic/control/graph_controller.hpp"
#include "dyadic/control/steady_state_fusion.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/report/cartpole_robustness.hpp"
#include "dyadic/sim/native_plant.hpp"
#include "dyadic/sim/run.hpp"
#include "dyadic/sim/sensors.hpp"
#include "dyadic/sim/swing_up_metrics.hpp"

namespace dyadic::report::cartpole {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Sums of squares over the cycles counted (t >= from).
struct Rms {
  double sum = 0.0;
  long n = 0;
  void add(double x) {
    if (std::isfinite(x)) sum += x * x, ++n;
  }
  double value() const { return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : kNaN; }
};

// One cycle's numbers for the pole's rate, kept until the next sample gives the plant's acceleration.
struct Cycle {
  double t = 0.0, v = 0.0, e = 0.0, n = 0.0, a_hat = 0.0, a_twin_est = kNaN, a_twin_true = kNaN;
  std::vector<double> rates, a_hats;  // per measured dof: the plant's rate and the prediction
};

// The controller of the run, wrapped: before each cycle it reads the estimate (the prior at t_k)
// and the accelerations the extrapolation is about to use, and runs the twin plant.
class Probe final : public sim::Controller {
 public:
  Probe(const sim::Scenario& sc, const sim::Plant& plant, std::unique_ptr<control::GraphController> inner,
        const FusionVariant& v, double from)
      : sc_(sc), cm_(sc.controller_model()), plant_(plant), inner_(std::move(inner)), v_(v), from_(from),
        setup_(sim::run_setup(sc)), twin_(cm_), sv_(cm_), est_(cm_), twin_start_(cm_) {
    const sim::CartPoleDofs d = sim::find_cartpole_dofs(cm_);
    pole_ = d.phi, cart_ = d.x;
    const auto& meas = sc.measurement.dofs;
    pole_meas_ = static_cast<int>(std::find(meas.begin(), meas.end(), pole_) - meas.begin());
    if (pole_meas_ >= static_cast<int>(meas.size())) throw std::invalid_argument("fusion experiment: the pole's angle is not measured");
    if (setup_.delay < 1) throw std::invalid_argument("fusion experiment: the controller needs delay >= 1 (the extrapolation to t + T)");
    same_model_ = !sc.controller_model_override && sc.controller_model_file.empty();
    if (v.oracle && !same_model_)
      throw std::invalid_argument("fusion experiment: the true-acceleration variant needs the controller's model to be the plant's");
    const control::Signals& s = inner_->graph().signals();
    estimate_ = s.id("estimate"), acc_ = s.id("accelerations");
    acc_error_.resize(meas.size());
  }

  void step(double t, const sim::Measurement& y, std::span<double> u) override {
    const double dt = sc_.sampling_period;
    control::Signals& sig = inner_->graph().signals();
    const model::State& x = plant_.state();
    const double v_true = sim::dof_rate(sc_.model, x, pole_);
    const double q_true = sim::dof_coordinate(sc_.model, x, pole_);
    if (t >= sc_.duration - 5.0 - 1e-9) {  // what the pole and the cart do in the scored last 5 s
      max_angle_ = std::max(max_angle_, std::abs(std::remainder(q_true - 0.5 * std::numbers::pi, 2.0 * std::numbers::pi)));
      stop_last_ = stop_last_ || plant_.dof_held()[cart_] != 0;
    }
    // The plant's acceleration over the last period closes the previous cycle's record.
    std::vector<double> rates(sc_.measurement.dofs.size());
    for (size_t i = 0; i < rates.size(); ++i) rates[i] = sim::dof_rate(sc_.model, x, sc_.measurement.dofs[i]);
    if (have_prev_) {
      close(prev_, (v_true - prev_.v) / dt, est_rate(sig));
      if (prev_.t >= from_)
        for (size_t i = 0; i < rates.size(); ++i) acc_error_[i].add(prev_.a_hats[i] - (rates[i] - prev_.rates[i]) / dt);
    }
    // The input the plant holds over [t_k, t_k+1): the one computed `delay` cycles ago, clipped.
    std::vector<double> held(u.size(), 0.0);
    bool clipped = false;
    if (static_cast<int>(u_history_.size()) >= setup_.delay) {
      held = u_history_.front();
      for (size_t p = 0; p < held.size() && p < setup_.u_lower.size(); ++p) {
        const double h = std::clamp(held[p], setup_.u_lower[p], setup_.u_upper[p]);
        clipped = clipped || h != held[p];
        held[p] = h;
      }
    }
    Cycle c;
    c.t = t, c.v = v_true;
    const bool started = k_ > 0;  // the first cycle builds the estimate from the measurement alone
    if (started) {
      sv_.unpack(sig[estimate_], est_);
      c.e = sim::dof_rate(cm_, est_, pole_) - v_true;
      angle_.add(t >= from_ ? std::remainder(sim::dof_coordinate(cm_, est_, pole_) - q_true, 2.0 * std::numbers::pi) : kNaN);
      c.n = y.qdot[pole_meas_] - v_true;
      c.a_hat = sig[acc_][6 * cm_.num_bodies() + pole_];
      c.rates = rates;
      for (int d : sc_.measurement.dofs) c.a_hats.push_back(sig[acc_][6 * cm_.num_bodies() + d]);
      c.a_twin_est = twin_rate_change(est_, held, t) / dt;
      std::vector<double> full;
      if (same_model_) c.a_twin_true = twin_rate_change(x, held, t, &full) / dt;
      if (v_.oracle && !full.empty()) {
        std::copy(full.begin(), full.end(), sig[acc_].begin());
        c.a_hat = c.a_twin_true;
        for (size_t i = 0; i < c.a_hats.size(); ++i) c.a_hats[i] = full[6 * cm_.num_bodies() + sc_.measurement.dofs[i]];
      }
      clipped_ += clipped;
      ++cycles_;
    }
    inner_->step(t, y, u);
    u_history_.emplace_back(u.begin(), u.end());
    while (static_cast<int>(u_history_.size()) > setup_.delay) u_history_.pop_front();
    prev_ = c, have_prev_ = started;
    ++k_;
  }

  FusionRun result() const {
    FusionRun r;
    r.rate_error = rate_.value(), r.angle_error = angle_.value(), r.noise_term = noise_.value();
    r.prediction_term = prediction_.value(), r.inconsistency = inconsistency_.value();
    r.state_error = state_error_.value(), r.model_error = model_error_.value(), r.fit_term = fit_.value();
    for (const Rms& a : acc_error_) r.acc_error.push_back(a.value());
    r.max_angle_last_deg = max_angle_ * 180.0 / std::numbers::pi, r.stop_last = stop_last_;
    r.clipped = cycles_ > 0 ? static_cast<double>(clipped_) / static_cast<double>(cycles_) : 0.0;
    return r;
  }

 private:
  double est_rate(const control::Signals& sig) {
    sv_.unpack(sig[estimate_], est_);
    return sim::dof_rate(cm_, est_, pole_);
  }

  // The recursion of cartpole_fusion.hpp for cycle c, with the plant's acceleration a and the next
  // prior's rate.
  void close(const Cycle& c, double a, double next_estimate_rate) {
    if (c.t < from_) return;
    const double dt = sc_.sampling_period;
    const double p = v_.p_qdot;
    const double e_next = next_estimate_rate - (c.v + dt * a);
    rate_.add(c.e);
    // The recursion's noise and fit parts are (6.6)'s: not split for a steady-state gain.
    const bool diagonal = v_.sigma_a.empty();
    if (diagonal) noise_.add(p * c.n);
    prediction_.add(dt * (c.a_hat - a));
    if (!v_.oracle) {  // the oracle extrapolates with no prediction to split
      inconsistency_.add(dt * (c.a_hat - c.a_twin_est));
      state_error_.add(dt * (c.a_twin_est - c.a_twin_true));
    }
    model_error_.add(dt * (c.a_twin_true - a));
    if (diagonal) fit_.add(e_next - ((1.0 - p) * c.e + p * c.n + dt * (c.a_hat - a)));
  }

  // The pole's rate change over one period of the twin plant (the controller's model) started at
  // `s` with input `u`; `full` (if given) gets every acceleration of the signal's layout.
  double twin_rate_change(const model::State& s, const std::vector<double>& u, double t, std::vector<double>* full = nullptr) {
    const double dt = sc_.sampling_period;
    try {
      twin_.reset(s, t);
      twin_start_ = twin_.state();
      twin_.set_input(u);
      twin_.advance(t + dt);
    } catch (const std::exception&) {
      return kNaN;
    }
    const model::State& e = twin_.state();
    if (full) {
      const int N = cm_.num_bodies();
      full->assign(6 * N + cm_.dofs.size(), 0.0);
      for (int b = 1; b <= N; ++b)
        for (int k = 0; k < 3; ++k) {
          (*full)[3 * (b - 1) + k] = (e.omega[b][k] - twin_start_.omega[b][k]) / dt;
          (*full)[3 * N + 3 * (b - 1) + k] = (e.Xdot[b][k] - twin_start_.Xdot[b][k]) / dt;
        }
      for (size_t d = 0; d < cm_.dofs.size(); ++d)
        (*full)[6 * N + d] = (sim::dof_rate(cm_, e, static_cast<int>(d)) - sim::dof_rate(cm_, twin_start_, static_cast<int>(d))) / dt;
    }
    return sim::dof_rate(cm_, e, pole_) - sim::dof_rate(cm_, twin_start_, pole_);
  }

  const sim::Scenario& sc_;
  const model::Model& cm_;
  const sim::Plant& plant_;
  std::unique_ptr<control::GraphController> inner_;
  FusionVariant v_;
  double from_;
  sim::RunSetup setup_;
  sim::NativePlant twin_;
  mechanics::StateVector sv_;
  model::State est_, twin_start_;
  int pole_ = -1, cart_ = -1, pole_meas_ = -1;
  double max_angle_ = 0.0;
  bool stop_last_ = false;
  bool same_model_ = true;
  control::SignalId estimate_, acc_;
  std::deque<std::vector<double>> u_history_;
  Cycle prev_;
  bool have_prev_ = false;
  long long k_ = 0;
  long cycles_ = 0, clipped_ = 0;
  std::vector<Rms> acc_error_;
  Rms rate_, angle_, noise_, prediction_, inconsistency_, state_error_, model_error_, fit_;
};

double median(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::ordered_json num(double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); }

}  // namespace

std::vector<FusionVariant> fusion_variants() {
  return {{"p = 1", 1.0, 1.0, false, {}},
          {"p = 0.4", 0.4, 0.4, false, {}},
          {"positions 0.4, rates 1", 0.4, 1.0, false, {}},
          {"positions 1, rates 0.4", 1.0, 0.4, false, {}},
          {"p = 0.4, true acceleration", 0.4, 0.4, true, {}}};
}

FusionRun run_fusion(const sim::Scenario& base, const FusionVariant& v, std::uint64_t seed, double from) {
  if (base.controller.type != sim::ControllerSpec::Type::external || base.controller.external_type != "cartpole_hierarchical")
    throw std::invalid_argument("fusion experiment: the scenario's controller must be cartpole_hierarchical");
  sim::Scenario sc = base;
  sc.measurement.seed = seed;
  auto o = std::any_cast<control::CartpoleControllerOptions>(sc.controller.external);
  const size_t nm = sc.measurement.dofs.size();
  o.fusion = {};
  o.fusion.p_q.assign(nm, v.p_q), o.fusion.p_qdot.assign(nm, v.p_qdot);
  if (!v.sigma_a.empty()) {
    if (v.sigma_a.size() != nm || sc.measurement.sigma_q.size() != nm || sc.measurement.sigma_qdot.size() != nm)
      throw std::invalid_argument("fusion experiment: the steady-state variant needs the noise and sigma_a of every measured dof");
    o.fusion = control::steady_state_gains(sc.sampling_period, sc.measurement.sigma_q, sc.measurement.sigma_qdot, v.sigma_a);
  }
  const std::unique_ptr<sim::Plant> plant = sim::make_plant("native", sc);
  auto inner = std::make_unique<control::GraphController>(control::build_cartpole_controller(sc.controller_model(), sc.measurement.dofs, o));
  Probe probe(sc, *plant, std::move(inner), v, from);
  sim::Sensors sensors(sc.model, sc.measurement);
  sim::SwingUpRecorder rec(sc.model);
  FusionRun r;
  try {
    sim::run(*plant, probe, sensors, sim::initial_state(sc), sim::run_setup(sc), &rec);
    r = probe.result();
  } catch (const std::runtime_error&) {
    r = probe.result();  // a non-finite input: the run failed where it stopped
  }
  const sim::SwingUpRecorder::Metrics m = rec.metrics(sim::kUprightTolerance, 5.0);
  r.seed = seed, r.in_band_last = m.in_band_last, r.rms_deg_last = m.rms_deg_last;
  r.success = std::isfinite(m.time_to_upright) && m.time_to_upright + 5.0 <= m.t_end;
  r.hit_stop = m.hit_stop;
  return r;
}

nlohmann::ordered_json fusion_experiment(const sim::Scenario& base, const std::vector<FusionVariant>& variants,
                                         std::uint64_t first, int n, int jobs) {
  using json = nlohmann::ordered_json;
  const int nv = static_cast<int>(variants.size());
  std::vector<FusionRun> runs(static_cast<size_t>(nv * n));
  parallel_for(nv * n, jobs, [&](int i) { runs[static_cast<size_t>(i)] = run_fusion(base, variants[i / n], first + static_cast<std::uint64_t>(i % n)); });
  json out = json::array();
  for (int v = 0; v < nv; ++v) {
    json rs = json::array();
    std::vector<double> band, rate, angle, noise, pred, inc, st, mod, fit;
    int kept = 0;
    double worst_band = 1.0, worst_rms = 0.0;
    for (int s = 0; s < n; ++s) {
      const FusionRun& r = runs[static_cast<size_t>(v * n + s)];
      rs.push_back({{"seed", r.seed}, {"in_band_last_5s", r.in_band_last}, {"rms_angle_last_5s_deg", r.rms_deg_last},
                    {"success", r.success}, {"rate_error", num(r.rate_error)}, {"angle_error", num(r.angle_error)},
                    {"noise_term", num(r.noise_term)}, {"prediction_term", num(r.prediction_term)},
                    {"inconsistency", num(r.inconsistency)}, {"state_error", num(r.state_error)},
                    {"model_error", num(r.model_error)}, {"fit_term", num(r.fit_term)}, {"clipped", r.clipped}, {"acc_error", r.acc_error}, {"hit_stop", r.hit_stop},
                    {"max_angle_last_5s_deg", r.max_angle_last_deg}, {"stop_last_5s", r.stop_last}});
      kept += r.in_band_last >= 0.99;
      worst_band = std::min(worst_band, r.in_band_last), worst_rms = std::max(worst_rms, r.rms_deg_last);
      rate.push_back(r.rate_error), angle.push_back(r.angle_error), noise.push_back(r.noise_term);
      pred.push_back(r.prediction_term), inc.push_back(r.inconsistency), st.push_back(r.state_error);
      mod.push_back(r.model_error), fit.push_back(r.fit_term), band.push_back(r.in_band_last);
    }
    const FusionVariant& fv = variants[static_cast<size_t>(v)];
    json gain = nullptr;
    if (!fv.sigma_a.empty()) {
      gain = json::array();
      for (size_t i = 0; i < fv.sigma_a.size(); ++i) {
        const control::FusionGain k = control::steady_state_gain(base.sampling_period, base.measurement.sigma_q.at(i),
                                                                 base.measurement.sigma_qdot.at(i), fv.sigma_a[i]);
        gain.push_back({{"dof", base.model.dofs[base.measurement.dofs[i]].name}, {"sigma_a", fv.sigma_a[i]},
                        {"qq", k.qq}, {"qv", k.qv}, {"vq", k.vq}, {"vv", k.vv}});
      }
    }
    int stops = 0, excursions = 0, falls_at_stop = 0, falls = 0;
    double worst_excursion = 0.0;
    for (int s = 0; s < n; ++s) {
      const FusionRun& r = runs[static_cast<size_t>(v * n + s)];
      stops += r.hit_stop;
      if (r.in_band_last >= 0.99) continue;
      // A seed out of the band: a brief excursion (the pole stays within 30 deg) or a fall.
      if (r.max_angle_last_deg <= 30.0) {
        ++excursions, worst_excursion = std::max(worst_excursion, r.max_angle_last_deg);
      } else {
        ++falls, falls_at_stop += r.stop_last;
      }
    }
    out.push_back({{"name", fv.name}, {"p_q", fv.p_q}, {"p_qdot", fv.p_qdot}, {"oracle", fv.oracle}, {"steady_state_gain", gain},
                   {"seeds_hit_stop", stops},
                   {"failures", {{"excursions", excursions}, {"largest_excursion_deg", worst_excursion}, {"falls", falls},
                                 {"falls_at_end_stop", falls_at_stop}}},
                   {"seeds", n}, {"first_seed", first}, {"kept_99", kept}, {"in_band_median", median(band)},
                   {"in_band_worst", worst_band}, {"rms_deg_worst", worst_rms},
                   {"median", {{"rate_error", num(median(rate))}, {"angle_error", num(median(angle))},
                               {"noise_term", num(median(noise))}, {"prediction_term", num(median(pred))},
                               {"inconsistency", num(median(inc))}, {"state_error", num(median(st))},
                               {"model_error", num(median(mod))}, {"fit_term", num(median(fit))}}},
                   {"runs", rs}});
  }
  return out;
}

sim::Scenario with_steady_state(const sim::Scenario& base, const std::vector<double>& sigma_q,
                                const std::vector<double>& sigma_qdot, const std::vector<double>& sigma_a) {
  if (base.controller.type != sim::ControllerSpec::Type::external || base.controller.external_type != "cartpole_hierarchical")
    throw std::invalid_argument("steady-state fusion: the scenario's controller must be cartpole_hierarchical");
  const size_t nm = base.measurement.dofs.size();
  if (sigma_q.size() != nm || sigma_qdot.size() != nm || sigma_a.size() != nm)
    throw std::invalid_argument("steady-state fusion: needs sigma_q, sigma_qdot and sigma_a for every measured dof");
  sim::Scenario sc = base;
  auto o = std::any_cast<control::CartpoleControllerOptions>(sc.controller.external);
  o.fusion = control::steady_state_gains(sc.sampling_period, sigma_q, sigma_qdot, sigma_a);
  sc.controller.external = o;
  // The builder of the scenario's controller reads these options (scenario_controllers.cpp).
  return sc;
}

nlohmann::ordered_json noise_band(const sim::Scenario& base, const Setup& setup, int n) {
  using json = nlohmann::ordered_json;
  const std::pair<const char*, Start> starts[] = {{"A", Start{.x = 1.0}}, {"B", Start{.x = 0.0}}};
  const int per = n + 1;  // the noise seeds and one run without noise
  std::vector<Outcome> res(static_cast<size_t>(2 * per));
  parallel_for(2 * per, setup.jobs, [&](int i) {
    Condition c{.start = starts[i / per].second};
    if (i % per < n) c.noise_seed = static_cast<std::uint64_t>(i % per + 1);
    res[static_cast<size_t>(i)] = run(apply(base, c, setup));
  });
  json out = json::object();
  for (int s = 0; s < 2; ++s) {
    json runs = json::array();
    int kept = 0, stops = 0;
    for (int k = 0; k < n; ++k) {
      const Outcome& o = res[static_cast<size_t>(s * per + k)];
      runs.push_back({{"seed", k + 1}, {"in_band_last_5s", o.in_band_last}, {"rms_angle_last_5s_deg", o.rms_deg_last},
                      {"success", o.success}, {"hit_stop", o.hit_stop}});
      kept += o.in_band_last >= 0.99;
      stops += o.in_band_last < 0.99 && o.hit_stop;
    }
    const Outcome& quiet = res[static_cast<size_t>(s * per + n)];
    out[starts[s].first] = {{"seeds", n}, {"kept_99", kept}, {"failed_hit_stop", stops}, {"runs", runs},
                            {"without_noise", {{"success", quiet.success}, {"time_to_upright", num(quiet.time_to_upright)}}}};
  }
  return out;
}

std::vector<std::vector<double>> tune_steady_state(const sim::Scenario& base, std::uint64_t first, int n, int iterations, int jobs) {
  std::vector<std::vector<double>> history;
  FusionVariant v{"p = 1", 1.0, 1.0, false, {}};
  for (int it = 0; it <= iterations; ++it) {
    std::vector<FusionRun> runs(static_cast<size_t>(n));
    parallel_for(n, jobs, [&](int i) { runs[static_cast<size_t>(i)] = run_fusion(base, v, first + static_cast<std::uint64_t>(i)); });
    std::vector<double> sigma;
    for (size_t d = 0; d < base.measurement.dofs.size(); ++d) {
      std::vector<double> e;
      for (const FusionRun& r : runs) e.push_back(r.acc_error[d]);
      sigma.push_back(median(e));
    }
    history.push_back(sigma);
    v = {"steady state", 1.0, 1.0, false, sigma};
  }
  return history;
}

nlohmann::ordered_json fusion_report(const sim::Scenario& case8, const sim::Scenario& ours, const Setup& setup, bool full) {
  using json = nlohmann::ordered_json;
  constexpr std::uint64_t kTuneFirst = 1001;  // tuned here, measured on seeds 1-20
  constexpr int kSeeds = 20;
  const std::vector<double> sigma_a = tune_steady_state(case8, kTuneFirst, kSeeds, 0, setup.jobs).back();
  std::vector<FusionVariant> variants;
  for (const FusionVariant& v : fusion_variants())
    if (full || v.oracle || v.p_q == v.p_qdot) variants.push_back(v);
  variants.push_back({"steady state", 1.0, 1.0, false, sigma_a});
  json j;
  j["tuning"] = {{"seeds", {kTuneFirst, kTuneFirst + kSeeds - 1}}, {"sigma_a", sigma_a},
                 {"how", "median over the tuning seeds of the rms prediction error a^ - a of the p = 1 runs, per measured dof"}};
  j["variants"] = fusion_experiment(case8, variants, 1, kSeeds, setup.jobs);
  j["steady_state_noise_band"] = noise_band(with_steady_state(ours, setup.noise_sigma_q, setup.noise_sigma_qdot, sigma_a), setup, kSeeds);
  return j;
}

}  // namespace dyadic::report::cartpole
