#include "dyadic/lsq/codegen.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include "dyadic/lsq/dense_reduction.hpp"

namespace dyadic::lsq {

namespace {

// Accumulates the statements of the reduction, split into helper functions of bounded length so
// that the compiler's time stays linear in the program size.
class Emitter {
 public:
  explicit Emitter(int per_function) : per_function_(per_function) {}
  void line(const std::string& s) {
    if (count_ == 0) open();
    body_ << "  " << s << "\n";
    ++count_;
  }
  // Statements of one step stay in one function.
  void end_block() {
    if (count_ >= per_function_) close();
  }
  void finish() {
    if (count_ > 0) close();
  }
  std::string parts() const { return parts_.str(); }
  int num_parts() const { return num_parts_; }

 private:
  void open() { body_ << "static void part" << num_parts_ << "(double* __restrict B, double* __restrict d, double* __restrict eps) {\n"; }
  void close() {
    body_ << "}\n\n";
    parts_ << body_.str();
    body_.str("");
    count_ = 0;
    ++num_parts_;
  }
  int per_function_, count_ = 0, num_parts_ = 0;
  std::ostringstream body_, parts_;
};

std::string slot(int s) { return "B[" + std::to_string(s) + "]"; }

}  // namespace

GeneratedCode generate_cpp(const Plan& plan, const CodegenOptions& opt) {
  const int n = plan.n, m = plan.m;
  GeneratedCode out;
  FlopCount& f = out.flops;
  std::vector<char> live(plan.num_slots, 0);  // slot holds a value (else it is a structural zero)

  std::ostringstream load;
  for (size_t e = 0; e < plan.a_slot.size(); ++e) {
    load << "  B[" << plan.a_slot[e] << "] = a[" << e << "];\n";
    live[plan.a_slot[e]] = 1;
  }
  for (int i = 0; i < m; ++i)
    if (plan.b_slot[i] >= 0) load << "  B[" << plan.b_slot[i] << "] = b[" << i << "];\n", live[plan.b_slot[i]] = 1;
  for (int k = 0; k < n; ++k) {
    if (plan.zd_slot[k] >= 0) load << "  B[" << plan.zd_slot[k] << "] = -zd[" << plan.perm[k] << "];\n", live[plan.zd_slot[k]] = 1;
    load << "  d[" << k << "] = d0[" << plan.perm[k] << "];\n";
  }
  for (int i = 0; i < m; ++i) {  // epsilon rule thresholds (see pivot_threshold)
    load << "  d[" << n + i << "] = d1[" << i << "];\n  { double big = 0.0;";
    for (int e = plan.a_row_start[i]; e < plan.a_row_start[i + 1]; ++e) load << " big = maxabs(big, a[" << e << "]);";
    if (plan.b_slot[i] >= 0) load << " big = maxabs(big, b[" << i << "]);";
    load << " eps[" << i << "] = threshold(d1[" << i << "], big); }\n";
  }

  Emitter em(opt.statements_per_function);
  const auto& G = plan.groups;
  for (size_t s = 0; s < plan.steps.size(); ++s) {
    const int p = plan.steps[s].p, r = n + plan.steps[s].r;
    const std::string dp = "d[" + std::to_string(p) + "]", dr = "d[" + std::to_string(r) + "]";
    // (4.36) without a branch: both quotients are formed and the epsilon rule selects, which keeps
    // the program one basic block (cheap to compile, nothing to mispredict).
    em.line("{ const double brp = " + slot(plan.step_rp[s]) + ", t = " + dr + " * brp, dpn = " + dp +
            " + t * brp; const bool ok = dpn > eps[" + std::to_string(plan.steps[s].r) + "];");
    const int g0 = plan.group_start[2 * s], g1 = plan.group_start[2 * s + 1], g2 = plan.group_start[2 * s + 2];
    bool need_kr = g2 > g1;  // k_r multiplies live entries of the r row only
    for (int g = g0; g < g1; ++g)
      for (int k = 0; k < G[g].len; ++k) need_kr = need_kr || live[G[g].r_slot + k];
    const std::string eps = "eps[" + std::to_string(plan.steps[s].r) + "]";
    em.line(std::string("  const double c = ok ? ") + dp + " / dpn : 1.0;" + (need_kr ? " const double kr = ok ? t / dpn : 0.0;" : "") +
            " " + dr + " = c * " + dr + "; " + dp + " = dpn; " + eps + " = follow_weight(" + eps + ", c);");
    f += FlopCount{1, 0, 3, need_kr ? 2 : 1};
    for (int g = g0; g < g1; ++g)  // (4.37), (4.38) fused on the p row's columns
      for (int k = 0; k < G[g].len; ++k) {
        const std::string ps = slot(G[g].p_slot + k), rs = slot(G[g].r_slot + k);
        if (live[G[g].r_slot + k]) {
          em.line("  { const double ro = " + rs + ", po = " + ps + "; " + rs + " = ro - brp * po; " + ps + " = c * po + kr * ro; }");
          f += FlopCount{1, 1, 3, 0};
        } else {  // the r row is filled: b_rj = 0
          em.line("  " + rs + " = -brp * " + ps + "; " + ps + " *= c;");
          f.mul += 2;
          live[G[g].r_slot + k] = 1;
        }
      }
    for (int g = g1; g < g2; ++g)  // (4.38) where the p row is filled
      for (int k = 0; k < G[g].len; ++k) {
        em.line("  " + slot(G[g].p_slot + k) + " = kr * " + slot(G[g].r_slot + k) + ";");
        f.mul += 1;
        live[G[g].p_slot + k] = 1;
      }
    em.line("}");
    em.end_block();
  }
  em.finish();

  std::ostringstream back;  // (4.30): z_k = z~_d,k - sum_j u_kj z_j, written in original order
  for (int k = n - 1; k >= 0; --k) {
    const int first = plan.row_start[k], last = plan.row_start[k + 1];
    const bool has_last = plan.last_slot[k] >= 0;
    back << "  z[" << plan.perm[k] << "] = ";
    if (has_last) back << "-" << slot(last - 1);
    else back << "0.0";
    for (int e = first; e < (has_last ? last - 1 : last); ++e) {
      back << " - " << slot(e) << " * z[" << plan.perm[plan.slot_col[e]] << "]";
      f.sub += 1, f.mul += 1;
    }
    back << ";\n";
  }
  std::ostringstream objective;  // (4.29)
  objective << "  double J = 0.0;\n";
  for (int i = n; i < n + m; ++i)
    if (plan.last_slot[i] >= 0)
      objective << "  J += d[" << i << "] * " << slot(plan.last_slot[i]) << " * " << slot(plan.last_slot[i]) << ";\n";

  std::ostringstream src;
  src.precision(17);
  src << "// Generated by dyadic: straight-line dyadic reduction (4.36)-(4.38), back substitution (4.30)\n"
      << "// and minimum (4.29) for one fixed pattern. n = " << n << ", m = " << m << ", nnz(A) = " << plan.a_slot.size()
      << ", steps = " << plan.steps.size() << ",\n// column order " << to_string(plan.order) << ", sequence rule "
      << to_string(plan.rule) << ". Operations: + " << f.add << "  - " << f.sub << "  x " << f.mul << "  / " << f.div
      << " (the interpreter executes " << plan.executed.total() << "; Table 4.1 count " << plan.total().total() << ").\n"
      << "// Do not edit: regenerate from the plan.\n"
      << "// No headers: the unit is self-contained so that it compiles fast.\n\n";
  if (!opt.name_space.empty()) src << "namespace " << opt.name_space << " {\n\n";
  src << "namespace {\n\n"
      << "inline double maxabs(double big, double x) { const double a = x < 0 ? -x : x; return a > big ? a : big; }\n\n"
      << "inline double floored(double t) { return t > " << kEpsilonFloor << " ? t : " << kEpsilonFloor << "; }  // dyadic::lsq::floored\n"
      << "inline double threshold(double d, double big) { return floored(" << kPivotTolerance << " * d * big * big); }  // pivot_threshold\n"
      << "inline double follow_weight(double eps, double c) { return floored(c * eps); }  // dyadic::lsq::follow_weight\n\n";
  src << em.parts() << "}  // namespace\n\n"
      << "double " << opt.function_name
      << "(const double* a, const double* b, const double* d1, const double* zd, const double* d0, double* z) {\n"
      << "  double B[" << std::max(plan.num_slots, 1) << "];\n  double d[" << std::max(n + m, 1) << "];\n  double eps["
      << std::max(m, 1) << "];\n"
      << "  (void)b; (void)zd; (void)d; (void)eps;\n"
      << load.str();
  for (int k = 0; k < em.num_parts(); ++k) src << "  part" << k << "(B, d, eps);\n";
  src << back.str() << objective.str() << "  return 0.5 * J;\n}\n";
  if (!opt.name_space.empty()) src << "\n}  // namespace " << opt.name_space << "\n";
  out.source = src.str();
  return out;
}

}  // namespace dyadic::lsq
