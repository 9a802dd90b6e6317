// The estimate's kinematics, computed once per cycle and shared by the nodes that need it (the
// coordination level's body and contact positions, the dynamical constraints' task fill): the
// state unpacked from its signal and the link-chain recursions (5.4)-(5.10) evaluated for it.
//
// The node "estimate kinematics" updates it from its input signal; nodes holding the shared object
// read it after that node in the same cycle (the graph orders them: add it first in its level).
#pragma once

#include <memory>
#include <string>

#include "dyadic/control/node.hpp"
#include "dyadic/mechanics/kinematics.hpp"
#include "dyadic/mechanics/state_vector.hpp"
#include "dyadic/model/model.hpp"

namespace dyadic::control {

class EstimateKinematics {
 public:
  explicit EstimateKinematics(const model::Model& model) : model_(model), sv_(model), state_(model), kin_(model) {}
  /// Unpacks v (StateVector layout) and evaluates the recursions. No allocation.
  void update(std::span<const double> v) {
    sv_.unpack(v, state_);
    kin_.update(model_, state_);
  }
  const model::Model& model() const { return model_; }
  const model::State& state() const { return state_; }
  const mechanics::Kinematics& kinematics() const { return kin_; }

 private:
  const model::Model& model_;
  mechanics::StateVector sv_;
  model::State state_;
  mechanics::Kinematics kin_;
};

/// Updates a shared EstimateKinematics from signal `input` (default "estimate").
class EstimateKinematicsNode final : public Node {
 public:
  EstimateKinematicsNode(std::shared_ptr<EstimateKinematics> shared, Level level = Level::coordination,
                         std::string input = "estimate", std::string name = "estimate kinematics")
      : Node(std::move(name), level), shared_(std::move(shared)) {
    inputs_ = {{std::move(input), mechanics::StateVector(shared_->model()).size(), "estimate"}};
  }
  void bind(const Signals& s) override { in_ = s.id(inputs_[0].name); }
  void evaluate(Signals& s) override { shared_->update(s[in_]); }

 private:
  std::shared_ptr<EstimateKinematics> shared_;
  SignalId in_;
};

}  // namespace dyadic::control
