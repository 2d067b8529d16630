// The terminal problem of the thesis (eqs. 2.6–2.7) at a fixed final time τ:
//   minimise J(τ, u) = ½ ‖W (x(τ) − x_d)‖²
// over piecewise-constant controls within box bounds, discretised by RK4.
// Immutable once built; every evaluation writes only into the caller's workspace.
#pragma once

#include <vector>

#include "engine/compiled_model.hpp"
#include "engine/integrators/rk4.hpp"
#include "engine/model/model.hpp"

namespace attain {

struct TerminalProblemData {
  ModelPtr model;                  // the dynamics and the RK4 integrator that runs them
  std::vector<double> parameters;  // p, one value per model parameter
  std::vector<double> x0;
  std::vector<double> target;   // x_d
  std::vector<double> weights;  // diagonal of W (empty: all ones)
  std::vector<double> lower;    // per control (empty: the model's defaults)
  std::vector<double> upper;
  TimeGrid grid;
};

class TerminalProblem {
 public:
  // Checks every field; throws InputError naming the offending one.
  explicit TerminalProblem(TerminalProblemData data);
  // The same checks, and the model's defaults filled in, without building the
  // problem (which holds N·m bounds: a spec's sizes are checked before that).
  [[nodiscard]] static TerminalProblemData validated(TerminalProblemData data);

  [[nodiscard]] const Model& model() const { return *data_.model; }
  [[nodiscard]] const Rk4Integrator& integrator() const { return data_.model.rk4(); }
  [[nodiscard]] const TerminalProblemData& data() const { return data_; }
  [[nodiscard]] const TimeGrid& grid() const { return data_.grid; }
  [[nodiscard]] int num_states() const { return model().num_states(); }
  [[nodiscard]] int num_controls() const { return model().num_controls(); }
  [[nodiscard]] int num_variables() const { return data_.grid.intervals * num_controls(); }
  // Bounds expanded to all N·m variables (interval-major).
  [[nodiscard]] const std::vector<double>& lower_bounds() const { return lower_all_; }
  [[nodiscard]] const std::vector<double>& upper_bounds() const { return upper_all_; }

  // The same problem at another final time (same N, s, bounds, target).
  [[nodiscard]] TerminalProblem with_tau(double tau) const;
  [[nodiscard]] TerminalProblem with_intervals(int intervals) const;

  // J(τ, u); +inf when the trajectory blows up (NaN or inf). Leaves the
  // trajectory in ws.nodes.
  double cost(const double* u, Rk4Workspace& ws) const;

  // J and ∂J/∂u (size N·m) in one forward and one reverse sweep; optionally
  // ∂J/∂τ. Leaves the trajectory and the costate in ws. Returns +inf (and
  // leaves grad untouched) when the trajectory blows up.
  double cost_gradient(const double* u, double* grad, Rk4Workspace& ws, double* grad_tau = nullptr) const;

  // Residual r = W (x(τ) − x_d) of the trajectory currently in ws.
  void residual(const Rk4Workspace& ws, double* r) const;

  // r and its Jacobian S = ∂r/∂u (n × N·m, row-major) from one forward sweep and n
  // reverse sweeps (one per residual). Returns J = ½‖r‖², +inf on a blow-up.
  double residual_jacobian(const double* u, double* r, double* S, Rk4Workspace& ws) const;

 private:
  double simulate_cost(const double* u, Rk4Workspace& ws, bool with_jacobians) const;

  TerminalProblemData data_;
  std::vector<double> lower_all_, upper_all_;
};

}  // namespace attain
