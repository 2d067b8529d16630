// Solving one terminal problem from one starting control.
#pragma once

#include <string>
#include <vector>

#include "engine/optim/optimizer.hpp"
#include "engine/problems/terminal_problem.hpp"

namespace attain {

enum class OptimizerMethod { kLbfgsb, kThesisCg, kProjectedLm };

std::string_view to_string(OptimizerMethod m);
// "lm", "lbfgs" or "cg"; throws InputError naming `field` and the value otherwise.
OptimizerMethod parse_optimizer_method(const std::string& name, const std::string& field = "solver.method");

struct TerminalSolveOptions {
  OptimizerMethod method = OptimizerMethod::kProjectedLm;
  OptimizerOptions optimizer;
  // The optimiser minimises J / cost_scale (its cost_floor is then in those units
  // too). The optimisers' cost-change test is relative to max(|J|, 1): a scale at
  // the size of the J at hand makes it relative for small J.
  double cost_scale = 1.0;
};

struct TerminalSolution {
  std::vector<double> u;  // N·m control values, interval-major
  double cost = 0.0;      // J(τ, u)
  OptimizerSummary summary;
};

// Minimises J(τ, ·) from u0. The optimiser works on controls scaled to [-1, 1]
// by their bounds, so that forces of 15 N and torques of 5 N m weigh alike.
TerminalSolution solve_terminal(const TerminalProblem& problem, std::vector<double> u0,
                                const TerminalSolveOptions& options, Rk4Workspace& ws);

}  // namespace attain
