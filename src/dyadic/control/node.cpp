#include "dyadic/control/node.hpp"

namespace dyadic::control {

const char* to_string(Level level) {
  switch (level) {
    case Level::information: return "information processing";
    case Level::coordination: return "coordination";
    case Level::execution: return "execution";
  }
  return "?";
}

FunctionNode::FunctionNode(std::string name, Level level, std::vector<Port> inputs, std::vector<Port> outputs, Fn fn)
    : Node(std::move(name), level), fn_(std::move(fn)) {
  inputs_ = std::move(inputs);
  outputs_ = std::move(outputs);
}

void FunctionNode::bind(const Signals& signals) {
  in_.clear(), out_.clear();
  for (const Port& p : inputs_) in_.push_back(signals.id(p.name));
  for (const Port& p : outputs_) out_.push_back(signals.id(p.name));
}

LsqTask::LsqTask(lsq::Pattern pattern, lsq::Strategy strategy) : LsqTask(std::move(pattern), lsq::AnalyzeOptions{strategy}) {}

LsqTask::LsqTask(lsq::Pattern pattern, lsq::AnalyzeOptions options)
    : pattern_(std::move(pattern)), plan_(lsq::analyze(pattern_, options)), ws_(plan_), ws_resolve_(plan_), z_(pattern_.cols()) {
  values_.a.assign(pattern_.nnz(), 0.0);
  values_.b.assign(pattern_.rows(), 0.0);
  values_.d1.assign(pattern_.rows(), 1.0);
  values_.zd.assign(pattern_.cols(), 0.0);
  values_.d0.assign(pattern_.cols(), 0.0);
}

// With a tail, the first solve keeps its checkpoint only if the solve before it was re-solved:
// the copy costs about a tenth of a solve, and re-solves come in runs (a contact held at its floor,
// a cap over several cycles). Without one, resolve() solves fully in the second workspace.
double LsqTask::solve() {
  ws_.keep_checkpoint = resolved_;
  resolved_ = false;
  return lsq::solve(plan_, values_.view(), ws_, z_);
}

double LsqTask::resolve() {
  resolved_ = true;
  if (ws_.checkpoint_for == plan_.program.data()) return lsq::resolve_tail(plan_, values_.view(), ws_, z_);
  return lsq::solve(plan_, values_.view(), ws_resolve_, z_);
}

double LsqTask::solve(const lsq::ProblemValues& values, std::span<double> z) { return lsq::solve(plan_, values, ws_resolve_, z); }

ImplicitInfo LsqTask::info() const { return {pattern_.cols(), pattern_.rows(), pattern_.nnz(), static_cast<long long>(plan_.total().total())}; }

}  // namespace dyadic::control
