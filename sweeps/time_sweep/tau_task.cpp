#include "sweeps/time_sweep/tau_task.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/campaign/bytes.hpp"
#include "sweeps/time_sweep/starting_controls.hpp"

namespace attain::time_sweep {

namespace {

// Polishing converges J to this relative change per iteration (instead of the
// absolute δ that the classification of τ's needs), so that the costate of a
// nearly-reached τ is accurate enough for the sign check of eqs. 3.2–3.3.
constexpr double kPolishTolerance = 1e-13;

}  // namespace

TauTask make_tau_task(int id, int round, double tau, int intervals, const std::vector<std::string>& kinds,
                      std::vector<WarmStart> warm) {
  TauTask t{id, round, tau, intervals, {}, std::move(warm), 0.0};
  for (const auto& kind : kinds) {
    if (kind != "warm") {
      t.starts.push_back({kind, -1});
      continue;
    }
    for (std::size_t w = 0; w < t.warm.size(); ++w) t.starts.push_back({"warm", static_cast<int>(w)});
  }
  if (t.starts.empty()) t.starts.push_back({"zero", -1});
  return t;
}

std::string pack_tau_task(const TauTask& t) {
  campaign::ByteWriter w;
  w.i64(t.id);
  w.i64(t.round);
  w.f64(t.tau);
  w.i64(t.intervals);
  w.f64(t.polish_scale);
  w.i64(static_cast<std::int64_t>(t.starts.size()));
  for (const StartChoice& s : t.starts) {
    w.str(s.kind);
    w.i64(s.warm_index);
  }
  w.i64(static_cast<std::int64_t>(t.warm.size()));
  for (const WarmStart& s : t.warm) {
    w.str(s.name);
    w.f64s(s.u);
    w.i64(s.intervals);
  }
  return w.take();
}

TauTask unpack_tau_task(const std::string& bytes) {
  campaign::ByteReader r(bytes);
  TauTask t;
  t.id = static_cast<int>(r.i64());
  t.round = static_cast<int>(r.i64());
  t.tau = r.f64();
  t.intervals = static_cast<int>(r.i64());
  t.polish_scale = r.f64();
  const auto starts = r.i64();
  for (std::int64_t k = 0; k < starts; ++k) {
    StartChoice s;
    s.kind = r.str();
    s.warm_index = static_cast<int>(r.i64());
    t.starts.push_back(std::move(s));
  }
  const auto warm = r.i64();
  for (std::int64_t k = 0; k < warm; ++k) {
    WarmStart s;
    s.name = r.str();
    s.u = r.f64s();
    s.intervals = static_cast<int>(r.i64());
    t.warm.push_back(std::move(s));
  }
  ATTAIN_ASSERT(r.done(), "a task message has bytes left over");
  return t;
}

TauTaskSolver::TauTaskSolver(const TimeSweepConfig& config) : config_(config) {
  TerminalProblemData d = config.problem;
  d.grid.tau = config.tau_max;
  base_ = std::make_unique<TerminalProblem>(d);  // validates the problem once
  full_n_ = base_->grid().intervals;
  floor_ = 0.5 * std::pow(0.1 * config.phi_tolerance, 2);
  if (config.solve.optimizer.cost_floor > 0.0) floor_ = config.solve.optimizer.cost_floor;
}

TerminalProblem TauTaskSolver::problem_for(const TauTask& t) const {
  TerminalProblemData d = base_->data();
  d.grid.tau = t.tau;
  d.grid.intervals = t.intervals;
  return TerminalProblem(d);
}

TerminalSolveOptions TauTaskSolver::options_for(const TauTask& t) const {
  TerminalSolveOptions options = config_.solve;
  options.optimizer.cost_floor = floor_;
  if (t.polish_scale > 0.0) {
    options.cost_scale = t.polish_scale;
    options.optimizer.cost_floor = floor_ / t.polish_scale;
    options.optimizer.cost_change_tolerance = kPolishTolerance;
    // Enough for the switching structure; polishing is for the costate, not for τ*.
    options.optimizer.max_evaluations = std::min(options.optimizer.max_evaluations, 800);
  }
  return options;
}

StartOutcome TauTaskSolver::solve_part(const TauTask& t, int part, Rk4Workspace& ws) const {
  const StartChoice& start = t.starts[part];
  StartOutcome o;
  o.name = start.warm_index >= 0 ? t.warm[start.warm_index].name : start.kind;
  o.solution.cost = std::numeric_limits<double>::infinity();
  try {
    const TerminalProblem problem = problem_for(t);
    if (start.warm_index >= 0) {
      const WarmStart& w = t.warm[start.warm_index];
      if (w.u.size() != static_cast<std::size_t>(w.intervals) * problem.num_controls()) {
        o.error = "no control to start from (the task it comes from failed)";
        return o;
      }
    }
    std::vector<double> u0 = start.warm_index >= 0
                                 ? resample_control(t.warm[start.warm_index].u, t.warm[start.warm_index].intervals,
                                                    t.intervals, problem.num_controls())
                                 : starting_control(problem, start.kind);
    o.solution = solve_terminal(problem, std::move(u0), options_for(t), ws);
    if (!std::isfinite(o.solution.cost))
      o.error = o.solution.summary.message.empty() ? "non-finite cost" : o.solution.summary.message;
  } catch (const InternalError&) {
    throw;  // a bug: not a task's numerical trouble
  } catch (const std::exception& e) {
    o.solution.cost = std::numeric_limits<double>::infinity();
    o.error = e.what();
  }
  return o;
}

// Starts after the first that reached do not count, whether they ran or not, so
// the result is the one a sequential run over the starts gives, whatever the
// thread count.
TauResult TauTaskSolver::assemble(const TauTask& t, std::vector<std::optional<StartOutcome>>& starts,
                                  Rk4Workspace& ws) const {
  TauResult r;
  r.id = t.id;
  r.round = t.round;
  r.tau = t.tau;
  r.intervals = t.intervals;
  StopReason reason = StopReason::kNumericalFailure;
  try {
    bool have = false;
    std::string failures;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      const std::optional<StartOutcome>& o = starts[k];
      if (!o) continue;  // skipped: only after the start that reached, where the loop has stopped
      const TerminalSolution& s = o->solution;
      r.iterations += s.summary.iterations;
      r.evaluations += s.summary.evaluations();
      r.trace.append(static_cast<int>(k), s.summary);
      if (!std::isfinite(s.cost)) {
        failures += (failures.empty() ? "" : "; ") + o->name + ": " + o->error;
        continue;
      }
      if (!have || s.cost < r.J) {
        have = true;
        r.J = s.cost;
        r.u = s.u;
        reason = s.summary.reason;
        r.best_start = o->name;
      }
      if (r.J <= floor_) break;  // no later start can matter
    }
    const TerminalProblem problem = problem_for(t);
    // A near miss is where the classification of τ is decided, and where the
    // optimisers' absolute cost-change test stops too early (J is tiny): continue
    // from the best start to a relative tolerance before calling τ unreached.
    if (have && t.polish_scale == 0.0 && r.J > floor_ && std::sqrt(2.0 * r.J) < kNearMiss * config_.phi_tolerance) {
      TerminalSolveOptions tight = options_for(t);
      tight.cost_scale = r.J;
      tight.optimizer.cost_floor = floor_ / r.J;
      tight.optimizer.cost_change_tolerance = kPolishTolerance;
      tight.optimizer.max_evaluations = std::min(tight.optimizer.max_evaluations, 800);
      const TerminalSolution s = solve_terminal(problem, r.u, tight, ws);
      r.iterations += s.summary.iterations;
      r.evaluations += s.summary.evaluations();
      r.trace.append(static_cast<int>(starts.size()), s.summary);  // the polish: the solve after the starts
      if (std::isfinite(s.cost) && s.cost < r.J) {
        r.J = s.cost;
        r.u = s.u;
        reason = s.summary.reason;
        r.best_start += "+polish";
      }
    }
    if (!have) {
      r.status = TaskStatus::failure(failures, reason);
    } else {
      r.phi = std::sqrt(2.0 * r.J);
      r.reached = r.phi <= config_.phi_tolerance;
      // "ok" only for a converged stop; a limit or a failed line search still
      // leaves a usable control, but says so.
      r.status = TaskStatus::finished(reason);
      problem.cost(r.u.data(), ws);
      const int n = problem.num_states();
      const double* xf = ws.nodes.data() + static_cast<std::size_t>(problem.grid().steps()) * n;
      r.final_state.assign(xf, xf + n);
    }
  } catch (const InternalError&) {
    throw;  // a bug: not a task's numerical trouble
  } catch (const std::exception& e) {
    r.status = TaskStatus::failure(e.what(), reason);
  }
  return r;
}

void TauTaskSolver::check_resumed(const TauTask& t, const TauResult& r) const {
  if (r.tau != t.tau || r.intervals != t.intervals || r.round != t.round)
    throw InputError("cannot resume: stored task " + std::to_string(t.id) + " (tau = " + format_number(r.tau) +
                     ", N = " + std::to_string(r.intervals) + ") is not the task this spec plans (tau = " +
                     format_number(t.tau) + ", N = " + std::to_string(t.intervals) + ")");
}

}  // namespace attain::time_sweep
