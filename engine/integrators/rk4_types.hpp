// Data of an RK4 integration over piecewise-constant controls: the time grid,
// the caller-owned workspace and the result of a forward sweep.
#pragma once

#include <vector>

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
  // steps × 4 stages × [f_x | f_u | f_t] (n × (n+m+1), column-major), filled when
  // the forward sweep is asked for Jacobians: the reverse sweep then needs no
  // further model evaluation.
  std::vector<double> jacobians;
  bool has_jacobians = false;
  std::vector<double>
      final_costate;  // ∂J/∂x(τ) (n × n seeds for the residual Jacobian), set by the caller of the adjoint
  std::vector<double> stage, stage_bar, fx, fu, ft, lam, xbar, kbar, tmp;

  void resize(int n, int m, int steps, bool with_jacobians);
};

struct Rk4Result {
  bool finite = true;    // false when a state became NaN or infinite
  int failed_step = -1;  // the first step that produced a non-finite state
};

}  // namespace attain
