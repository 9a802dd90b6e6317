// Scoring of a legged run (the walking benchmark, thesis section 6.2) from the plant's true state:
// whether and when the robot fell, its foot strikes, how far and how fast it went, and what that
// cost. A RunObserver for any model with contact normal dofs (docs/scenario-format.md, key "walk"
// of summary.json, lists the definitions).
//
// Parts of the model it relies on:
//  * contact hinge: a hinge from the ground with a contact normal dof (Dof::contact_normal); its
//    other body is a foot, each of its contact normals is one of the foot's contact points, on the
//    ground while the plant holds it or while its height s' - lower <= contact_tolerance;
//  * torso: the body whose centre and orientation stand for the robot's (body 1 unless named);
//  * the bodies have no geometry: a body other than a foot touches the ground when its centre or a
//    joint point between two such bodies (an inner frame origin of their hinge, mechanics::Kinematics)
//    is below the ground (height <= 0 along -gravity). A joint with a foot is a point of the foot:
//    the biped's ankle sits at the heel's height.
//  * a ground profile (WalkOptions::ground, planar): every height is measured from the ground
//    under the point, h(x): a contact point's height s' - lower - h(x), a body centre's or joint's
//    y - h(x), the torso's (y - h(x)) against its value at t = 0.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "dyadic/ga/spinor.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/model/ground.hpp"
#include "dyadic/model/model.hpp"
#include "dyadic/sim/run.hpp"

namespace dyadic::sim {

struct WalkOptions {
  std::string torso;              ///< the torso's body name; empty: body 1
  double fall_height = 0.6;       ///< fallen once the torso centre is below this fraction of its height at t = 0
  double fall_tilt = std::numbers::pi / 4;  ///< or once the torso has turned this far from its start [rad]
  double contact_tolerance = 1e-6;          ///< a contact point within this height is on the ground [m]
  double settle = 5.0;            ///< mean_velocity, step_length, step_frequency: after this time [s]
  /// A foot that comes down after less time than this in the air bounced: not a new strike [s].
  double min_swing = 0.1;
  /// The ground's height profile (scenario `ground:`); flat by default.
  model::GroundProfile ground{};
};

struct WalkMetrics {
  bool fell = false;
  std::optional<double> t_fall;   ///< the first sample at which a fall criterion held [s]
  /// "torso low", "torso tilted", "<body> on the ground", "<hinge> on the ground" (its joint) or
  /// "plant failed"
  std::string fall_cause;
  long long steps = 0;            ///< foot strikes over the run
  double distance = 0.0;          ///< torso centre x: last sample - first [m]
  std::optional<double> mean_velocity;   ///< torso x travelled after `settle` / the time [m/s]
  std::optional<double> step_length;     ///< the same x / the strikes after `settle` [m]
  std::optional<double> step_frequency;  ///< strikes after `settle` per second [1/s]
  double work = 0.0;                     ///< sum over actuators and samples of |u p| dt [J]
  std::optional<double> cost_of_transport;  ///< work / (m_total |g| |distance|), |distance| > 0.01 m
  double max_penetration = 0.0;   ///< largest depth of a contact point below its surface [m]
};

class WalkRecorder final : public RunObserver {
 public:
  /// Whether the model has contact normal dofs (a legged run, which gets these metrics).
  static bool applies(const model::Model& model);

  /// Throws std::invalid_argument if the model has no contact hinge or no torso (or it is a foot).
  explicit WalkRecorder(const model::Model& model, WalkOptions options = {});
  void on_sample(const Sample& s) override;

  /// The plant ended the run early at t (it failed): a robot not yet fallen counts as fallen there,
  /// cause "plant failed" (a run that cannot go on is not a walk that kept going).
  void plant_failed(double t);
  /// When the robot fell (a sample time), if it has.
  std::optional<double> t_fall() const { return t_fall_; }

  WalkMetrics metrics() const;
  /// The object "walk" of summary.json: fell, t_fall, fall_cause, steps, distance, mean_velocity,
  /// step_length, step_frequency, cost_of_transport, max_penetration (null where undefined).
  nlohmann::ordered_json to_json() const;

  int torso() const { return torso_; }
  /// The feet (body indices), in the order of their first contact hinge.
  std::vector<int> feet() const;

 private:
  struct Foot {
    int body = 0;
    std::vector<int> normals;  ///< contact normal dofs of its contact hinges
    bool down = false;         ///< at least one of them on the ground at the last sample
    double t_lift = 0.0;       ///< when it last left the ground [s]
  };
  bool on_ground(const Sample& s, int dof) const;
  double height(const ga::Vec3& p) const { return ga::dot(p, up_); }
  /// Height of p above the ground under it (the profile's h(p.x) subtracted when it is not flat).
  double clearance(const ga::Vec3& p) const { return terrain_ ? height(p) - opt_.ground.height(p.x) : height(p); }
  /// Height of contact normal d's point above its surface (and the ground profile under it).
  double contact_height(const model::State& st, int d) const;
  /// The first fall criterion that holds at this sample, or empty.
  std::string fall_cause(const model::State& st);

  const model::Model& model_;
  WalkOptions opt_;
  mechanics::Kinematics kin_;
  int torso_ = 1;
  ga::Vec3 up_;                              ///< -gravity, unit
  double mass_ = 0.0, g_ = 0.0;              ///< total moving mass, |gravity|
  std::vector<Foot> feet_;
  std::vector<int> normals_;                 ///< every contact normal dof
  bool terrain_ = false;                     ///< a non-flat ground profile
  std::vector<model::GroundContact> contact_of_;  ///< per dof (terrain): its contact (normal = -1: none)
  std::vector<int> bodies_;                  ///< non-foot moving bodies (their centres are checked)
  std::vector<std::pair<int, int>> joints_;  ///< (hinge, frame) of the joint points checked

  bool started_ = false;
  double x0_ = 0.0, h0_ = 0.0;               ///< torso x and height at the first sample
  ga::Vec3 torso_up_;                        ///< the torso's initially upward axis, body frame
  double t_last_ = 0.0, x_last_ = 0.0;
  std::optional<double> t_settle_, x_settle_;  ///< the first sample at or after `settle`
  long long steps_ = 0, steps_after_settle_ = 0;
  double power_last_ = 0.0, work_ = 0.0, max_penetration_ = 0.0;
  std::optional<double> t_fall_;
  std::string fall_cause_;
};

}  // namespace dyadic::sim
