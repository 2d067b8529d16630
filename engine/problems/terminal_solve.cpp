#include "engine/problems/terminal_solve.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

std::string_view to_string(OptimizerMethod m) {
  switch (m) {
    case OptimizerMethod::kLbfgsb:
      return "lbfgs";
    case OptimizerMethod::kThesisCg:
      return "cg";
    case OptimizerMethod::kProjectedLm:
      return "lm";
  }
  return "unknown";
}

OptimizerMethod parse_optimizer_method(const std::string& name, const std::string& field) {
  return parse_choice<OptimizerMethod>(
      field, name,
      {{"lm", OptimizerMethod::kProjectedLm}, {"lbfgs", OptimizerMethod::kLbfgsb}, {"cg", OptimizerMethod::kThesisCg}});
}

namespace {

// J as a function of the scaled controls v = (u − centre) / half_range.
class ScaledTerminalObjective final : public BoxObjective, public BoxLeastSquares {
 public:
  ScaledTerminalObjective(const TerminalProblem& p, Rk4Workspace& ws, double cost_scale)
      : p_(p), ws_(ws), inv_scale_(1.0 / cost_scale) {
    const auto& lo = p.lower_bounds();
    const auto& hi = p.upper_bounds();
    centre_.resize(lo.size());
    half_.resize(lo.size());
    for (std::size_t k = 0; k < lo.size(); ++k) {
      centre_[k] = 0.5 * (lo[k] + hi[k]);
      half_[k] = hi[k] > lo[k] ? 0.5 * (hi[k] - lo[k]) : 1.0;
    }
    u_.resize(lo.size());
    g_.resize(lo.size());
  }

  double cost(const double* v) override { return inv_scale_ * p_.cost(to_controls(v), ws_); }

  double cost_gradient(const double* v, double* grad) override {
    const double J = p_.cost_gradient(to_controls(v), g_.data(), ws_);
    if (std::isfinite(J))
      for (std::size_t k = 0; k < g_.size(); ++k) grad[k] = inv_scale_ * g_[k] * half_[k];
    return inv_scale_ * J;
  }

  [[nodiscard]] int num_residuals() const override { return p_.num_states(); }

  // r/√scale and ∂(r/√scale)/∂v, so that ½‖r‖² is J / scale as for the other methods.
  double residual_jacobian(const double* v, double* r, double* S) override {
    const std::size_t V = u_.size();
    const int n = p_.num_states();
    S_.resize(static_cast<std::size_t>(n) * V);
    const double J = p_.residual_jacobian(to_controls(v), r, S_.data(), ws_);
    if (!std::isfinite(J)) return J;
    const double f = std::sqrt(inv_scale_);
    for (int i = 0; i < n; ++i) {
      r[i] *= f;
      for (std::size_t k = 0; k < V; ++k) S[i * V + k] = f * S_[i * V + k] * half_[k];
    }
    return inv_scale_ * J;
  }

  const double* to_controls(const double* v) {
    for (std::size_t k = 0; k < u_.size(); ++k) u_[k] = centre_[k] + half_[k] * v[k];
    return u_.data();
  }
  [[nodiscard]] double to_scaled(double u, std::size_t k) const { return (u - centre_[k]) / half_[k]; }
  [[nodiscard]] std::vector<double> scaled_lower() const { return bound(p_.lower_bounds()); }
  [[nodiscard]] std::vector<double> scaled_upper() const { return bound(p_.upper_bounds()); }

 private:
  [[nodiscard]] std::vector<double> bound(const std::vector<double>& b) const {
    std::vector<double> v(b.size());
    for (std::size_t k = 0; k < b.size(); ++k) v[k] = to_scaled(b[k], k);
    return v;
  }

  const TerminalProblem& p_;
  Rk4Workspace& ws_;
  double inv_scale_;
  std::vector<double> centre_, half_, u_, g_, S_;
};

}  // namespace

TerminalSolution solve_terminal(const TerminalProblem& problem, std::vector<double> u0,
                                const TerminalSolveOptions& options, Rk4Workspace& ws) {
  ATTAIN_ASSERT(static_cast<int>(u0.size()) == problem.num_variables(), "the starting control has the wrong size");
  ATTAIN_ASSERT(options.cost_scale > 0.0 && std::isfinite(options.cost_scale), "cost_scale must be positive");
  ScaledTerminalObjective objective(problem, ws, options.cost_scale);
  std::vector<double> v(u0.size());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = objective.to_scaled(u0[k], k);
  const std::vector<double> lo = objective.scaled_lower(), hi = objective.scaled_upper();

  TerminalSolution s;
  switch (options.method) {
    case OptimizerMethod::kLbfgsb:
      s.summary = minimize_lbfgsb(objective, lo, hi, v, options.optimizer);
      break;
    case OptimizerMethod::kThesisCg:
      s.summary = minimize_thesis_cg(objective, lo, hi, v, options.optimizer);
      break;
    case OptimizerMethod::kProjectedLm:
      s.summary = minimize_projected_lm(objective, lo, hi, v, options.optimizer);
      break;
  }
  const double* u = objective.to_controls(v.data());
  s.u.assign(u, u + v.size());
  // Clipping guards against rounding in the scaling, so bounds hold exactly.
  for (std::size_t k = 0; k < s.u.size(); ++k)
    s.u[k] = std::clamp(s.u[k], problem.lower_bounds()[k], problem.upper_bounds()[k]);
  s.summary.cost *= options.cost_scale;
  for (IterationRecord& r : s.summary.trace) {  // in J's own units, as the summary's cost
    r.cost *= options.cost_scale;
    r.projected_gradient *= options.cost_scale;
  }
  s.cost = s.summary.cost;
  return s;
}

}  // namespace attain
