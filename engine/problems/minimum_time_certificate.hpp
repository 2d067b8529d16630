// The certificate of a polished minimum time: checks of a bang-bang solution of the
// switching-time problem (switching_time_newton.hpp) by means that do not share the
// polishing integrator, each checkable on its own:
//   1. the control re-simulated by CVODES (Adams for a non-stiff model, BDF for a
//      stiff one, rtol 1e-12): the distance it leaves to the target;
//   2. the conditioning of ∂r/∂(s, τ): full column rank means the solution is isolated
//      (with more unknowns than equations: τ strictly least on the solution set, the
//      Lagrangian's Hessian positive definite on J's null space);
//   3. the minimum principle (thesis eqs. 3.2–3.3): with the multiplier μ of min τ s.t.
//      r = 0 (Jᵀμ = −e_τ), the costates ψ(t) = Φ(t,0)^{-T}Φ(τ,0)ᵀWμ give the switching
//      functions σ_j = ψᵀ∂f/∂u_j, which must have the bound's sign on every arc (checked
//      at evenly spaced samples and at the switches) and vanish at each control's
//      switches; when μ is not unique the one-parameter family is searched, and an
//      abnormal multiplier (ψ0 = 0) is tried;
//   4. the same structure at a slightly shorter τ must stay away from the target.
// Every threshold is an option, with the reason for its default.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "engine/problems/switching_time_newton.hpp"
#include "engine/problems/terminal_problem.hpp"

namespace attain {

struct MinimumTimeCertificate {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string integrator;               // the independent one, with its tolerances
  double independent_distance = kNaN;   // ‖W(x(τ) − x_d)‖ by that integrator
  double integrator_difference = kNaN;  // ‖x(τ)‖ difference between the two integrators
  std::vector<double> singular_values;  // of ∂r/∂(s, τ)
  double condition = kNaN;              // largest / smallest singular value
  int rank = 0;
  int unknowns = 0;
  bool isolated = false;                               // full column rank, or τ strictly least (below)
  double reduced_hessian_min = kNaN;                   // more unknowns than equations: the least eigenvalue of
                                                       // the Lagrangian's Hessian on J's null space
  double multiplier_residual = kNaN;                   // ‖Jᵀμ + e_τ‖ (0 at a stationary point)
  std::vector<double> sign_agreement;                  // per control: share of samples on the bound σ_j's sign picks
  std::vector<double> worst_sign_violation;            // per control: largest wrong-signed |σ_j| / max |σ_j|
  std::vector<double> switching_function_at_switches;  // per control: max |σ_j(s)| / max |σ_j|
  std::vector<int> singular;                           // per control: 1 if σ_j vanishes on the whole horizon
  bool abnormal = false;                               // the multiplier has ψ0 = 0 (Jᵀμ = 0): a tangential approach
  double hamiltonian_deviation = kNaN;  // max |1 + ψᵀf| / (1 + max |ψᵀf|) (0 for an autonomous model)
  double shorter_tau = kNaN;            // τ*(1 − 10⁻³)
  double shorter_tau_distance = kNaN;   // the nearest the structure gets there
  bool certified = false;
  std::string verdict;  // plain words: what holds, or what failed
  // The switching functions at the samples (for the file and the plots).
  std::vector<double> t;      // samples
  std::vector<double> sigma;  // |t| × m
};

struct CertificateOptions {
  double rtol = 1e-12;  // the independent integrator's (its atol is 1e-2 of it)
  // CVODES's steps at most: at rtol 1e-12 a long horizon takes millions; a bound that
  // still ends a runaway integration.
  long max_steps = 5000000;
  // × the states' size: how near the independent integration must end. Four orders
  // above its rtol: the two integrators' own errors, summed over the horizon.
  double distance = 1e-8;
  // A singular value counted in the rank: beyond a condition of 1e8, τ is not known to 1e-9.
  double rank = 1e-8;
  // ‖Jᵀμ + e_τ‖ at most: a multiplier that makes the switches stationary.
  double multiplier = 1e-6;
  // × ‖H‖: the reduced Hessian's least eigenvalue above this is positive (the
  // differences' noise is about 1e-7 of ‖H‖; a wide margin).
  double reduced_hessian = 1e-4;
  // Evenly spaced samples of the switching functions (and the switches themselves): a
  // wrong sign on a stretch shorter than τ/samples can be missed.
  int samples = 400;
  // × τ: samples this near a switch are not sign-checked (σ passes through 0 there).
  double switch_window = 1e-9;
  // × max |σ_j|: a wrong-signed σ_j up to this counts as agreeing (rounding).
  double sign = 1e-7;
  // × max |σ_j|: the largest wrong-signed σ_j, and |σ_j| at the control's own
  // switches, above this fail the certificate.
  double violation = 1e-6;
  double at_switch = 1e-6;
  // |1 + ψᵀf| / (1 + max |ψᵀf|) above this fails an autonomous model (its Hamiltonian is constant).
  double hamiltonian = 1e-6;
  // × the largest σ_j could be: a switching function below this on the whole horizon
  // vanishes (a singular arc).
  double singular = 1e-9;
  // The shorter-τ check at τ*(1 − shorter), solved by at most shorter_iterations
  // Gauss–Newton steps; it must stay shorter_margin times farther from the target
  // than the independent integration ends.
  double shorter = 1e-3;
  int shorter_iterations = 12;
  double shorter_margin = 1e3;
  void validate() const;  // InputError naming "polish.certificate.<field>"
};

// Certifies the solution seq, tau of problem (e: its evaluation with the Jacobian;
// x_polish: x(τ) by the polishing integrator); d: the terminal problem, validated.
void certify_minimum_time(const TerminalProblemData& d, const SwitchingTimeProblem& problem,
                          const std::vector<switching_time::Sequence>& seq, double tau,
                          const switching_time::Evaluation& e, const std::vector<double>& x_polish,
                          const CertificateOptions& options, MinimumTimeCertificate& cert);

}  // namespace attain
