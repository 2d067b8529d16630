// A bang-bang control described by its switching times instead of by N intervals,
// and the map from those times and the final time τ to the terminal residual
//   r(s, τ) = W (x(τ) − x_d)   (the states with a non-zero weight)
// with its exact Jacobian (issue #16: the polish of τ*).
//
// Why this form: on the N-interval grid a switch is located only to one interval
// and τ* carries the grid's O(τ/N) error. Here the trajectory is integrated arc by
// arc by an adaptive Dormand–Prince 5(4) pair at tight tolerance, restarted at
// every switch (the right-hand side jumps there), so nothing depends on N.
//
// The derivatives are those of the exact trajectory, not of a discrete scheme:
//   ∂x(τ)/∂s_k = Φ(τ, s_k) [f(s_k, x, u_before) − f(s_k, x, u_after)],
//   ∂x(τ)/∂τ   = f(τ, x(τ), u_last),
// with Φ the state-transition matrix. Each column Φ(t, s_k)·v_k is integrated
// forward beside the state (the variational equation S' = f_x S, started at s_k
// from the jump v_k), under the same error control as the state, so the
// Jacobian is as accurate as x(τ) (tests check it against finite differences).
#pragma once

#include <string>
#include <vector>

#include "engine/integrators/cvodes_sensitivity.hpp"
#include "engine/integrators/input_signal.hpp"
#include "engine/model/model.hpp"

namespace attain {

struct BangBangControl {
  int num_controls = 0;
  std::vector<double> arc_values;    // (K+1) × m, row-major: the control on each arc
  std::vector<int> switch_control;   // K: the control that changes at switch k
  std::vector<double> switch_times;  // K, non-decreasing, within [0, τ]
  double tau = 0.0;

  [[nodiscard]] int num_switches() const { return static_cast<int>(switch_times.size()); }
  [[nodiscard]] const double* arc(int a) const {
    return arc_values.data() + static_cast<std::size_t>(a) * num_controls;
  }
  // The switching times of control j, in order.
  [[nodiscard]] std::vector<double> times_of(int j) const;
  // The same control as a piecewise-constant input (for an independent integrator).
  [[nodiscard]] InputSignal as_input() const;
};

struct ArcIntegrationOptions {
  double rtol = 1e-12;
  double atol = 1e-14;
  long max_steps = 1000000;
};

// x(t) and Φ(t, 0) at chosen times: for the costates of the certificate.
struct TransitionSamples {
  std::vector<double> t;
  std::vector<double> x;    // |t| × n
  std::vector<double> phi;  // |t| × n × n, each Φ(t, 0) column-major
};

class SwitchingTimeProblem {
 public:
  // weights empty: all ones. Throws InputError on mismatched sizes.
  SwitchingTimeProblem(DynamicsPtr model, std::vector<double> parameters, std::vector<double> x0,
                       std::vector<double> target, std::vector<double> weights, ArcIntegrationOptions options = {});

  [[nodiscard]] const Model& model() const { return *model_; }
  [[nodiscard]] const std::vector<double>& parameters() const { return p_; }
  [[nodiscard]] const std::vector<double>& target() const { return target_; }
  // The states with a non-zero weight: one residual each.
  [[nodiscard]] const std::vector<int>& residual_states() const { return rows_; }
  [[nodiscard]] int num_residuals() const { return static_cast<int>(rows_.size()); }

  // r (num_residuals) and, when jac is not null, ∂r/∂(s_1..s_K, τ), row-major
  // num_residuals × (K+1). x_final (n), when not null, gets x(τ).
  IntegrationStatus residual(const BangBangControl& control, double* r, double* jac, double* x_final = nullptr) const;

  // x(t) and Φ(t, 0) at `times` (non-decreasing, within [0, τ]); a time equal to a
  // switch is taken after it.
  IntegrationStatus transition(const BangBangControl& control, const std::vector<double>& times,
                               TransitionSamples& out) const;

 private:
  DynamicsPtr model_;
  std::vector<double> p_, x0_, target_, weights_;
  std::vector<int> rows_;
  ArcIntegrationOptions options_;
};

}  // namespace attain
