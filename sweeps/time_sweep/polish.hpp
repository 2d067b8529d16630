// The polish of τ* (issue #16). The sweep's τ* is the first τ at which the
// piecewise-constant optimum gets φ ≤ tolerance: biased by about tol/|dφ/dτ|, with
// the grid's O(τ/N) error, and its switches located only to one interval. Here
// the sweep's solution gives the structure of the control (which control sits on
// which bound between which switches), and the switching-time problem
//   x(τ; s_1..s_K) = x_d   (the weighted states)
// is solved for the switching times and τ by Gauss–Newton with exact derivatives
// of the bang-bang trajectory (engine/problems/switching_time_problem.hpp). Nothing
// in the answer depends on N or on phi_tolerance.
//
// The answer comes with a certificate, each part checkable on its own:
//   - the polished control re-simulated by CVODES (BDF, rtol 1e-12): the distance
//     it leaves to the target;
//   - the minimum principle (thesis eqs. 3.2–3.3): with the multiplier μ of
//     min τ s.t. r(s, τ) = 0 (Jᵀμ = −e_τ), the costate ψ(t) = Φ(τ, t)ᵀ Wμ gives the
//     switching functions σ_j = ψᵀ ∂f/∂u_j; u_j must sit on its upper bound where
//     σ_j < 0 and on its lower bound where σ_j > 0, and σ_j must vanish at u_j's
//     switches. A σ_j that vanishes on a whole arc is a singular arc;
//   - the Jacobian's singular values (conditioning; full column rank means the
//     solution is isolated: no other τ with this structure nearby), and the
//     nearest the same structure gets to the target at τ*(1 − 10⁻³).
// A control with an interior or singular arc (a run of intervals between its bounds
// that is not a switch: switching_structure) is reported and not polished.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "engine/problems/minimum_time_certificate.hpp"
#include "engine/problems/switching_time_newton.hpp"
#include "engine/problems/switching_time_problem.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain {

struct PolishOptions {
  double rtol = 1e-12;  // the polishing integrator (Dormand–Prince 5(4))
  double atol = 1e-14;
  switching_time::SolveOptions solve;  // the Newton solves and the simplifications
  CertificateOptions certificate;      // the independent integrator and every check's threshold
  void validate() const;               // InputError naming "polish.rtol", ...
};

// The control's structure as the grid solution shows it (switching_structure:
// switches placed inside the intervals that hold them by the intervals' mean
// values). ok = false with the reason when some control has an interior or
// singular arc.
struct BangBangGuess {
  bool ok = false;
  std::string reason;
  BangBangControl control;
};
BangBangGuess bang_bang_structure(const std::vector<double>& u, int intervals, double tau,
                                  const std::vector<double>& lower, const std::vector<double>& upper,
                                  const ModelInfo& info);

using PolishCertificate = MinimumTimeCertificate;

// How the polish ended (its status says it in words, with the reason).
enum class PolishOutcome { kPolished, kSkipped, kFailed };
inline constexpr PolishOutcome kPolishOutcomes[] = {PolishOutcome::kPolished, PolishOutcome::kSkipped,
                                                    PolishOutcome::kFailed};
const char* to_string(PolishOutcome outcome);  // "polished", "skipped", "failed"

struct PolishResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  PolishOutcome outcome = PolishOutcome::kSkipped;
  // "polished", "skipped: <why>" or "failed: <why>".
  std::string status;
  bool polished = false;
  double grid_tau = kNaN;   // the sweep's τ*
  int from_task = -1;       // the sweep task whose structure was polished
  double tau = kNaN;        // the polished τ*
  BangBangControl control;  // its switching times
  int iterations = 0;
  double residual = kNaN;  // ‖W(x(τ) − x_d)‖ by the polishing integrator
  PolishCertificate certificate;
  double seconds = 0.0;
};

// From the sweep's outcome: the structure of the solution just below τ* (the
// bracket's unreached end, where the terminal problem's costate is non-zero and
// its optimum bang-bang), else at τ*; polished and certified. Never throws on
// numerical trouble: it is the result's status.
PolishResult polish_minimum_time(const TimeSweepConfig& config, const SweepOutcome& outcome,
                                 const PolishOptions& options = {});

// The same, never throwing: whatever happens to the polish (an exception too) is its
// result's status, so the sweep's results are kept. Runs as an OpenMP task (a sweep) and
// on a grid point's driver thread (a parameter sweep).
PolishResult polish_keeping_the_sweep(const TimeSweepConfig& config, const SweepOutcome& outcome) noexcept;

// The same from a given structure (tests, and the sweep above).
PolishResult polish_structure(const TerminalProblemData& problem, const BangBangControl& guess,
                              const PolishOptions& options = {});

}  // namespace attain
