// Solving the switching-time problem (switching_time_problem.hpp) for the switching
// times and τ of a bang-bang structure: what the polish of τ* runs
// (sweeps/time_sweep/polish.hpp) and its certificate re-uses
// (minimum_time_certificate.hpp).
//   - Gauss–Newton on r(s, τ) = 0, minimum-norm steps when there are more unknowns
//     than equations, damped to keep each control's switches ordered, backtracking
//     on ‖r‖;
//   - an arc that shrinks to nothing is removed and the simpler structure solved
//     again; a converged, nearly singular Jacobian means an arc that is only just
//     there (r quadratic in its length), which is dropped if the structure without
//     it still reaches the target;
//   - with more switching times than equations (a manifold of solutions), Newton on
//     the KKT conditions of min τ subject to r = 0, the Lagrangian's Hessian by
//     central differences of the exact Jᵀμ.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "engine/problems/switching_time_problem.hpp"
#include "engine/problems/terminal_problem.hpp"

namespace attain::switching_time {

// One control's bang-bang sequence: values[k] holds between times[k−1] and times[k].
struct Sequence {
  std::vector<double> values;
  std::vector<double> times;
};

// The per-control sequences merged into one control, switches in time order (a
// tie keeps the lower control first). order[k]: which unknown the merged switch k is.
BangBangControl merge(const std::vector<Sequence>& seq, double tau, std::vector<int>* order);
std::vector<Sequence> split(const BangBangControl& c);

struct Evaluation {
  IntegrationStatus status;
  Eigen::VectorXd r;
  Eigen::MatrixXd jac;  // in unknown order: each control's switches, then τ
  double norm = INFINITY;
};
Evaluation evaluate(const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq, double tau,
                    bool with_jacobian, std::vector<double>* x_final = nullptr);

struct NewtonOutcome {
  bool ok = false;
  std::string why;
  int iterations = 0;
  Evaluation last;
};

// Gauss–Newton on r(z) = 0 from seq and tau (updated), τ held fixed if asked (the
// certificate's shorter-τ check); tolerance 0: a least-squares solve.
NewtonOutcome gauss_newton(const SwitchingTimeProblem& problem, std::vector<Sequence>& seq, double& tau, bool fix_tau,
                           int max_iterations, double tolerance);
// ∇²_z (μᵀ r) by central differences of the exact Jᵀμ; false when a step cannot be made.
bool lagrangian_hessian(const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq, double tau,
                        const Eigen::VectorXd& mu, Eigen::MatrixXd& H);
// min τ subject to r(s, τ) = 0 from a feasible point: Newton on the KKT conditions.
NewtonOutcome kkt_newton(const SwitchingTimeProblem& problem, std::vector<Sequence>& seq, double& tau,
                         int max_iterations, double tolerance, Eigen::VectorXd& mu);

// The size of the problem's states (at least 1): what its tolerances scale with.
double norm_scale(const TerminalProblemData& d);

struct SolveOptions {
  int max_iterations = 60;  // per Newton solve
  // ‖r‖ at which a solve has converged, × norm_scale: the polishing integrator's
  // accuracy (rtol 1e-12) is the floor; a solve counts as converged up to 1e3 times it.
  double tolerance = 1e-12;
  // Structures tried at most (each simplification solves again): a sweep's solution
  // rarely holds more than one or two spurious arcs.
  int simplifications = 5;
  // × τ: an arc shorter than this has vanished.
  double vanished_arc = 1e-7;
  // Smallest over largest singular value below which a converged Jacobian is taken
  // as nearly singular (an arc only just there).
  double near_singular = 1e-6;
  void validate() const;  // InputError naming "polish.<field>"
};

struct Solution {
  NewtonOutcome newton;  // describes seq and tau as they are
  std::vector<Sequence> seq;
  double tau = 0.0;
  int iterations = 0;      // over every solve
  double tolerance = 0.0;  // the absolute tolerance used
};
// The switching times and τ of `guess`'s structure (or a simpler one) that reach the target.
Solution solve(const SwitchingTimeProblem& problem, const TerminalProblemData& d, const BangBangControl& guess,
               const SolveOptions& options);

}  // namespace attain::switching_time
