#include "engine/problems/terminal_problem.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

TerminalProblem::TerminalProblem(TerminalProblemData data) : data_(validated(std::move(data))) {
  const auto m = static_cast<std::size_t>(num_controls());
  const int N = data_.grid.intervals;
  lower_all_.resize(static_cast<std::size_t>(N) * m);
  upper_all_.resize(static_cast<std::size_t>(N) * m);
  for (int j = 0; j < N; ++j)
    for (std::size_t c = 0; c < m; ++c) {
      lower_all_[j * m + c] = data_.lower[c];
      upper_all_[j * m + c] = data_.upper[c];
    }
}

TerminalProblemData TerminalProblem::validated(TerminalProblemData d) {
  if (!d.model) throw InputError("terminal problem: no model");
  const ModelInfo& info = d.model->info();
  const auto n = static_cast<std::size_t>(info.num_states());
  const auto m = static_cast<std::size_t>(info.num_controls());
  if (d.parameters.empty()) d.parameters = info.default_parameters();
  if (d.weights.empty()) d.weights.assign(n, 1.0);
  if (d.lower.empty()) d.lower = info.default_lower();
  if (d.upper.empty()) d.upper = info.default_upper();

  const std::string model = "model '" + info.name + "'";
  // Fields as the sweep spec names them, so that its reader can say where they are.
  require_size("parameters", d.parameters, info.num_parameters(), model + " parameters");
  require_size("problem.x0", d.x0, static_cast<int>(n), model + " states");
  require_size("problem.target", d.target, static_cast<int>(n), model + " states");
  require_size("problem.weights", d.weights, static_cast<int>(n), model + " states");
  require_size("controls.lower", d.lower, static_cast<int>(m), model + " controls");
  require_size("controls.upper", d.upper, static_cast<int>(m), model + " controls");
  require_finite("parameters", d.parameters);
  require_finite("problem.x0", d.x0);
  require_finite("problem.target", d.target);
  require_finite("problem.weights", d.weights);
  require_finite("controls.lower", d.lower);
  require_finite("controls.upper", d.upper);
  for (std::size_t i = 0; i < n; ++i)
    if (d.weights[i] < 0.0)
      throw InputError("problem.weights[" + std::to_string(i) + "]",
                       format_number(d.weights[i]) + ": weights must not be negative");
  for (std::size_t c = 0; c < m; ++c)
    if (d.lower[c] > d.upper[c])
      throw InputError("controls.lower", "control '" + info.controls[c].name + "' has lower bound " +
                                             format_number(d.lower[c]) + " above its upper bound " +
                                             format_number(d.upper[c]));
  validate_grid(d.grid);
  return d;
}

TerminalProblem TerminalProblem::with_tau(double tau) const {
  TerminalProblemData d = data_;
  d.grid.tau = tau;
  return TerminalProblem(std::move(d));
}

TerminalProblem TerminalProblem::with_intervals(int intervals) const {
  TerminalProblemData d = data_;
  d.grid.intervals = intervals;
  return TerminalProblem(std::move(d));
}

double TerminalProblem::cost(const double* u, Rk4Workspace& ws) const { return simulate_cost(u, ws, false); }

double TerminalProblem::simulate_cost(const double* u, Rk4Workspace& ws, bool with_jacobians) const {
  const Rk4Result r =
      integrator().simulate(data_.parameters.data(), data_.x0.data(), data_.grid, u, ws, with_jacobians);
  if (!r.finite) return std::numeric_limits<double>::infinity();
  const int n = num_states();
  const double* xf = ws.nodes.data() + static_cast<std::size_t>(data_.grid.steps()) * n;
  double J = 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = data_.weights[i] * (xf[i] - data_.target[i]);
    J += 0.5 * e * e;
  }
  return std::isfinite(J) ? J : std::numeric_limits<double>::infinity();
}

double TerminalProblem::cost_gradient(const double* u, double* grad, Rk4Workspace& ws, double* grad_tau) const {
  const double J = simulate_cost(u, ws, true);
  if (!std::isfinite(J)) return J;
  const int n = num_states();
  const double* xf = ws.nodes.data() + static_cast<std::size_t>(data_.grid.steps()) * n;
  ws.final_costate.resize(n);
  double* lam = ws.final_costate.data();
  for (int i = 0; i < n; ++i) {
    const double w = data_.weights[i];
    lam[i] = w * w * (xf[i] - data_.target[i]);  // ψ(τ) of eq. 2.8ii, weighted
  }
  integrator().adjoint(data_.grid, lam, ws, grad, grad_tau);
  return J;
}

void TerminalProblem::residual(const Rk4Workspace& ws, double* r) const {
  const int n = num_states();
  const double* xf = ws.nodes.data() + static_cast<std::size_t>(data_.grid.steps()) * n;
  for (int i = 0; i < n; ++i) r[i] = data_.weights[i] * (xf[i] - data_.target[i]);
}

}  // namespace attain

namespace attain {

double TerminalProblem::residual_jacobian(const double* u, double* r, double* S, Rk4Workspace& ws) const {
  const double J = simulate_cost(u, ws, true);
  if (!std::isfinite(J)) return J;
  residual(ws, r);
  const int n = num_states();
  // ∂r_i/∂x(τ) = W_i e_i: the reverse sweep seeded there gives row i of S; the n
  // sweeps run side by side.
  ws.final_costate.assign(static_cast<std::size_t>(n) * n, 0.0);
  for (int i = 0; i < n; ++i) ws.final_costate[static_cast<std::size_t>(i) * n + i] = data_.weights[i];
  integrator().adjoint_rows(data_.grid, ws.final_costate.data(), n, ws, S);
  return J;
}

}  // namespace attain
