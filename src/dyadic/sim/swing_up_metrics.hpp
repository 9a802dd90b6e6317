// Scoring of a cart-pole swing-up (the first benchmark, thesis section 6.1.3) from the plant's true
// state: the angle from upright, the time after which the pole stays up, and a RunObserver that
// records a run and scores it. Shared by the baseline's and the hierarchical controller's tests and
// by `dyadic report cartpole`; controllers find the same dofs through find_cartpole_dofs.
//
// Conventions (examples/cartpole/cartpole.yaml): x = cart position along e1, phi = pole angle about
// e3 with phi = 0 along +e1, hanging at -pi/2, upright at +pi/2 (mod 2 pi).
#pragma once

#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "dyadic/model/model.hpp"
#include "dyadic/sim/run.hpp"

namespace dyadic::sim {

/// The dofs of a cart-pole, by Model::dofs index.
struct CartPoleDofs {
  int x = -1;    ///< the cart's slide
  int phi = -1;  ///< the pole's pin
};
/// The dofs named `x` and `phi`. Throws std::invalid_argument if one is missing.
CartPoleDofs find_cartpole_dofs(const model::Model& model, const std::string& x = "x", const std::string& phi = "phi");

/// The cart-pole with its cart mass, pole mass and pole length (the offsets of the pole's pin
/// links) scaled by f_m1, f_m2, f_l: a controller's wrong model. The thesis' parameter error e
/// "in the worst direction" (section 6.1.3) is (1 - e, 1 + e, 1 + e). Throws as find_cartpole_dofs.
model::Model scale_cartpole(model::Model model, double f_m1, double f_m2, double f_l);
/// scale_cartpole with the thesis' error e in the worst direction: m1 (1 - e), m2 (1 + e), l (1 + e).
model::Model cartpole_with_error(const model::Model& model, double e);

/// The band of the benchmark's success criterion: +-10 degrees of upright.
inline constexpr double kUprightTolerance = 10.0 * std::numbers::pi / 180.0;

/// theta = phi - pi/2 wrapped to (-pi, pi]: the angle from upright.
double angle_from_upright(double phi);

/// The first sample time t_k after which |angle_from_upright(phi)| <= tolerance holds for every
/// sample to the end; +inf if the last sample is outside. t and phi are the sampled trajectory.
double time_to_upright(std::span<const double> t, std::span<const double> phi, double tolerance = kUprightTolerance);

/// Records a cart-pole run (true x, phi; both inputs; stop events) and scores it.
class SwingUpRecorder final : public RunObserver {
 public:
  /// `dofs` defaults to find_cartpole_dofs(plant_model).
  explicit SwingUpRecorder(const model::Model& plant_model, CartPoleDofs dofs = {});
  void on_sample(const Sample& s) override;
  void on_event(const PlantEvent& e) override;

  struct Metrics {
    double time_to_upright = std::numeric_limits<double>::infinity();  ///< [s], see time_to_upright()
    double max_abs_x = 0.0;            ///< track usage [m]
    double max_abs_u_demanded = 0.0, max_abs_u_applied = 0.0;  ///< [N]
    bool hit_stop = false;             ///< the cart reached an end stop of the track
    double x_limit = 0.0;              ///< the track's half-length from the model [m]
    double t_end = 0.0;                ///< last sample [s]
    /// Tries: upward passes of the pole through the horizontal up to the final entry into the band
    /// (at least 1 for a pole that comes up); falls: exits from the band before it.
    int swings = 0, falls = 0;
    /// Over the last `hold` seconds of the run: the fraction of samples within the band, the rms
    /// angle from upright [deg].
    double in_band_last = 0.0, rms_deg_last = 0.0;
    /// Upright reached and held for at least `min_hold` to the end (so a pole merely passing
    /// upright at the end does not count), the track respected (no stop reached).
    bool success(double min_hold = 5.0) const {
      return time_to_upright + min_hold <= t_end && !hit_stop && max_abs_x < x_limit;
    }
  };
  /// `hold` [s]: the window at the end of the run for in_band_last and rms_deg_last.
  Metrics metrics(double tolerance = kUprightTolerance, double hold = 5.0) const;

  std::vector<double> t, x, phi, u_demanded, u_applied;

 private:
  CartPoleDofs dofs_;
  double x_limit_;
  bool hit_stop_ = false;
};

}  // namespace dyadic::sim
