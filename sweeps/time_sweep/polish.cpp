#include "sweeps/time_sweep/polish.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/integrators/cvodes_sensitivity.hpp"
#include "sweeps/time_sweep/switching_structure.hpp"

namespace attain {

const char* to_string(PolishOutcome outcome) {
  switch (outcome) {
    case PolishOutcome::kPolished:
      return "polished";
    case PolishOutcome::kSkipped:
      return "skipped";
    case PolishOutcome::kFailed:
      return "failed";
  }
  return "failed";
}

void PolishOptions::validate() const {
  auto positive_small = [](double v, const char* field) {
    if (!(v > 0.0 && v < 1e-3)) throw InputError(field, "must be in (0, 1e-3), got " + std::to_string(v));
  };
  positive_small(rtol, "polish.rtol");
  positive_small(atol, "polish.atol");
  solve.validate();
  certificate.validate();
}

using switching_time::Evaluation;
using switching_time::merge;
using switching_time::Sequence;

BangBangGuess bang_bang_structure(const std::vector<double>& u, int intervals, double tau,
                                  const std::vector<double>& lower, const std::vector<double>& upper,
                                  const ModelInfo& info) {
  const int m = info.num_controls();
  ATTAIN_ASSERT(static_cast<int>(u.size()) == intervals * m, "bang_bang_structure: u has the wrong size");
  BangBangGuess g;
  const std::vector<ControlArcs> arcs = switching_structure(u, intervals, lower, upper, tau);
  std::vector<Sequence> seq(m);
  for (int j = 0; j < m; ++j) {
    const ControlArcs& a = arcs[j];
    const std::size_t interior = a.arcs.find('0');
    if (interior != std::string::npos) {
      std::ostringstream why;
      why << "control " << info.controls[j].name
          << " is between its bounds from t = " << (interior == 0 ? 0.0 : a.switches[interior - 1]) << " to "
          << (interior + 1 == a.arcs.size() ? tau : a.switches[interior]) << " (arcs " << a.arcs
          << "): an interior or singular arc, which a bang-bang polish cannot represent";
      g.reason = why.str();
      return g;
    }
    for (char side : a.arcs) seq[j].values.push_back(side == '+' ? upper[j] : lower[j]);
    seq[j].times = a.switches;
  }
  g.control = merge(seq, tau, nullptr);
  g.ok = true;
  return g;
}

PolishResult polish_structure(const TerminalProblemData& problem_data, const BangBangControl& guess,
                              const PolishOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Checked, with the model's defaults filled in (parameters, weights, bounds).
  const TerminalProblemData d = TerminalProblem::validated(problem_data);
  PolishResult result;
  result.grid_tau = guess.tau;
  ArcIntegrationOptions arc;
  arc.rtol = options.rtol;
  arc.atol = options.atol;
  const SwitchingTimeProblem problem(d.model.dynamics(), d.parameters, d.x0, d.target, d.weights, arc);
  options.validate();
  switching_time::Solution solution = switching_time::solve(problem, d, guess, options.solve);
  const switching_time::NewtonOutcome& newton = solution.newton;
  const std::vector<Sequence>& seq = solution.seq;
  const double tau = solution.tau, tolerance = solution.tolerance;
  const int total = solution.iterations;
  result.iterations = total;
  if (!newton.ok) {
    result.outcome = PolishOutcome::kFailed;
    result.status = "failed: " + newton.why;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  std::vector<double> x_final;
  const Evaluation final_eval = switching_time::evaluate(problem, seq, tau, true, &x_final);
  result.polished = final_eval.status.ok && final_eval.norm <= 1e3 * tolerance;
  if (!result.polished) {
    result.outcome = PolishOutcome::kFailed;
    result.status = "failed: " + (final_eval.status.ok ? "the polished control ends " +
                                                             std::to_string(final_eval.norm) + " from the target"
                                                       : final_eval.status.message);
  } else {
    result.outcome = PolishOutcome::kPolished;
    result.status = "polished";
    result.tau = tau;
    result.control = merge(seq, tau, nullptr);
    result.residual = final_eval.norm;
    certify_minimum_time(d, problem, seq, tau, final_eval, x_final, options.certificate, result.certificate);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PolishResult polish_minimum_time(const TimeSweepConfig& config, const SweepOutcome& outcome,
                                 const PolishOptions& options) {
  PolishResult skipped;
  skipped.grid_tau = outcome.tau_star;
  if (!outcome.reached) {
    skipped.outcome = PolishOutcome::kSkipped;
    skipped.status = "skipped: the target was not reached (no minimum time to polish)";
    return skipped;
  }
  const ModelInfo& info = config.problem.model->info();
  const TerminalProblemData d = TerminalProblem::validated(config.problem);
  const std::vector<double>& lower = d.lower;
  const std::vector<double>& upper = d.upper;
  std::string reasons;
  PolishResult failed;
  // Below τ* first: there the terminal problem's optimum is strictly bang-bang.
  for (int task : {outcome.bracket_lo_task, outcome.optimal_task}) {
    if (task < 0 || task >= static_cast<int>(outcome.tasks.size()) || outcome.tasks[task].status.failed()) continue;
    const TauResult& r = outcome.tasks[task];
    const BangBangGuess guess = bang_bang_structure(r.u, r.intervals, r.tau, lower, upper, info);
    if (!guess.ok) {
      reasons += (reasons.empty() ? "" : "; ") + ("at tau = " + std::to_string(r.tau) + ": " + guess.reason);
      continue;
    }
    PolishResult p = polish_structure(d, guess.control, options);
    p.grid_tau = outcome.tau_star;
    p.from_task = task;
    if (p.polished && p.certificate.certified) return p;
    // Kept if nothing better comes: a polished answer before a failed one.
    if (failed.status.empty() || (p.polished && !failed.polished)) failed = p;
  }
  if (!failed.status.empty()) return failed;
  skipped.outcome = PolishOutcome::kSkipped;
  skipped.status = "skipped: " + (reasons.empty() ? std::string("no solved task to take the structure from") : reasons);
  return skipped;
}

PolishResult polish_keeping_the_sweep(const TimeSweepConfig& config, const SweepOutcome& outcome) noexcept {
  PolishResult failed;
  try {
    return polish_minimum_time(config, outcome);
  } catch (const std::exception& e) {
    failed.outcome = PolishOutcome::kFailed;
    failed.status = std::string("failed: ") + e.what();
  } catch (...) {
    failed.outcome = PolishOutcome::kFailed;
    failed.status = "failed: an exception that is not a std::exception";
  }
  return failed;
}

}  // namespace attain
