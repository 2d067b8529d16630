// What a time-optimal solution looks like: the state and costate trajectories of
// the kept control, its switching function, the times at which each control
// switches between its bounds, and the check of thesis eqs. 3.2–3.3 (a bang-bang
// control sits on the bound that minimises the Hamiltonian: u = upper where the
// switching function is negative, lower where it is positive).
#pragma once

#include <vector>

#include "engine/problems/terminal_problem.hpp"

namespace attain {

struct OptimalTrajectory {
  double tau = 0.0;
  int intervals = 0;
  std::vector<double> t;                 // RK4 nodes, steps + 1
  std::vector<double> x;                 // (steps+1) × n
  std::vector<double> psi;               // (steps+1) × n: discrete costate, ψ(τ) = W²(x(τ) − x_d)
  std::vector<double> t_interval_start;  // N: start of each control interval
  std::vector<double> u;                 // N × m
  // N × m: σ_j = (∂J/∂u_j) / Δt, the discrete counterpart of ∂H/∂u = f_uᵀψ.
  std::vector<double> switching_function;
  std::vector<std::vector<double>> switching_times;  // per control
  std::vector<double> bang_fraction;                 // per control: share of intervals on a bound
  std::vector<double> sign_agreement;                // per control: share of bang intervals on the
                                                     // bound −sign(σ) picks (|σ| above noise)
};

OptimalTrajectory compute_optimal_trajectory(const TerminalProblem& problem, const std::vector<double>& u);

}  // namespace attain
