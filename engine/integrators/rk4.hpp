// Classical fixed-step RK4 over piecewise-constant controls, and its exact
// discrete adjoint.
//
// The interval [0, τ] is cut into N control intervals of equal length, each
// integrated with s RK4 steps of h = τ/(N s); the control of interval j is held
// over all stages of all its steps. `adjoint` is the reverse sweep of exactly
// those arithmetic operations (the derivative of the discrete map, not a
// discretisation of the continuous costate equation), so the gradient it returns
// is the exact gradient of the discretised cost: with respect to every control
// value, the initial state and the final time τ (through h).
#pragma once

#include <vector>

#include "engine/model/model.hpp"

namespace attain {

struct TimeGrid {
  double tau = 1.0;
  int intervals = 1;           // N piecewise-constant control intervals
  int steps_per_interval = 1;  // s RK4 steps in each interval

  [[nodiscard]] int steps() const { return intervals * steps_per_interval; }
  [[nodiscard]] double step() const { return tau / steps(); }
  [[nodiscard]] double interval_length() const { return tau / intervals; }
};

// Scratch memory for one trajectory. Owned by the caller, one per thread; sized
// on first use and reused without allocation afterwards.
struct Rk4Workspace {
  std::vector<double> nodes;    // (steps+1) × n: x at every step boundary
  std::vector<double> slopes;   // steps × 4 × n: the stage slopes k1..k4
  std::vector<double> costate;  // (steps+1) × n: discrete costate λ_k = ∂J/∂x_k
  std::vector<double> final_costate;  // ∂J/∂x(τ), set by the caller of rk4_adjoint
  std::vector<double> stage, stage_bar, fx, fu, ft, lam, xbar, kbar, tmp;

  void resize(int n, int m, int steps);
};

struct Rk4Result {
  bool finite = true;     // false when a state became NaN or infinite
  int failed_step = -1;   // the first step that produced a non-finite state
};

// Integrates x' = f(t, x, u, p) from x0 under the controls u (interval-major:
// u[j*m + c] is control c on interval j). Fills ws.nodes and ws.slopes.
Rk4Result rk4_simulate(const Model& model, const double* p, const double* x0,
                       const TimeGrid& grid, const double* u, Rk4Workspace& ws);

// Reverse sweep after rk4_simulate with the same arguments. lambda_final is
// ∂J/∂x(τ). Writes ∂J/∂u (size N*m) to grad_u, and optionally ∂J/∂τ and
// ∂J/∂x0 (size n). Fills ws.costate.
void rk4_adjoint(const Model& model, const double* p, const TimeGrid& grid, const double* u,
                 const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                 double* grad_tau = nullptr, double* grad_x0 = nullptr);

}  // namespace attain
