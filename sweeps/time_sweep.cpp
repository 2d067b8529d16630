#include "sweeps/time_sweep.hpp"

#include <omp.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/starting_controls.hpp"

namespace attain {

std::string_view to_string(SweepStrategy s) { return s == SweepStrategy::kGrid ? "grid" : "thesis"; }

SweepStrategy parse_sweep_strategy(const std::string& name) {
  if (name == "grid") return SweepStrategy::kGrid;
  if (name == "thesis") return SweepStrategy::kThesis;
  throw InputError("unknown sweep strategy '" + name + "' (use \"grid\" or \"thesis\")");
}

void TimeSweepConfig::validate() const {
  auto finite_positive = [](double v, const char* key) {
    if (!std::isfinite(v) || v <= 0.0)
      throw InputError(std::string(key) + " = " + format_number(v) + " must be positive and finite");
  };
  finite_positive(tau_min, "sweep.tau_min");
  finite_positive(tau_max, "sweep.tau_max");
  if (tau_min >= tau_max)
    throw InputError("sweep.tau_min = " + format_number(tau_min) + " must be below sweep.tau_max = " +
                     format_number(tau_max));
  if (points < 2) throw InputError("sweep.points = " + std::to_string(points) + " must be at least 2");
  finite_positive(phi_tolerance, "sweep.phi_tolerance");
  finite_positive(refine_to, "sweep.refine_to");
  if (refine_points < 1)
    throw InputError("sweep.refine_points = " + std::to_string(refine_points) + " must be at least 1");
  if (coarse_intervals < 0 || coarse_intervals > problem.grid.intervals)
    throw InputError("sweep.coarse_intervals = " + std::to_string(coarse_intervals) +
                     " must be between 0 (off) and controls.intervals = " +
                     std::to_string(problem.grid.intervals));
  if (coarse_intervals > 0 && problem.grid.intervals % coarse_intervals != 0)
    throw InputError("sweep.coarse_intervals = " + std::to_string(coarse_intervals) +
                     " must divide controls.intervals = " + std::to_string(problem.grid.intervals) +
                     " (so that coarse controls resample exactly)");
  if (threads < 1) throw InputError("threads = " + std::to_string(threads) + " must be at least 1");
  validate_start_kinds(grid_starts, "solver.starts");
  validate_start_kinds(refine_starts, "solver.refine_starts");
}

int default_coarse_intervals(int intervals) {
  if (intervals < 200) return 0;
  for (int d = intervals / 10; d >= 20; --d)
    if (intervals % d == 0) return d;
  return 0;
}

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct WarmStart {
  std::string name;  // e.g. "warm:tau=1.16"
  std::vector<double> u;
  int intervals;
};

struct TauTask {
  int id;
  int round;
  double tau;
  int intervals;
  std::vector<std::string> starts;  // "warm" expands to the warm list
  std::vector<WarmStart> warm;
  double polish_scale = 0.0;  // > 0: a polishing solve, J measured in these units
};

// Polishing converges J to this relative change per iteration (instead of the
// absolute δ that the classification of τ's needs), so that the costate of a
// nearly-reached τ is accurate enough for the sign check of eqs. 3.2–3.3.
constexpr double kPolishTolerance = 1e-13;

// φ below this many tolerances counts as a near miss, solved to a relative tolerance.
constexpr double kNearMiss = 30.0;

// How much closer than uniform the k-section points cluster around a secant
// estimate of τ*.
constexpr double kGuidedShrink = 4.0;

class SweepRunner {
 public:
  SweepRunner(const TimeSweepConfig& c, const TaskSink& sink, const ResumeCache* resume, const StopRequest& stop)
      : c_(c), sink_(sink), stop_(stop) {
    if (resume != nullptr)
      for (const TauResult& r : *resume) cache_.emplace(r.id, &r);
    TerminalProblemData d = c.problem;
    d.grid.tau = c.tau_max;
    base_ = std::make_unique<TerminalProblem>(d);  // validates the problem once
    full_n_ = base_->grid().intervals;
    coarse_n_ = c.coarse_intervals > 0 ? c.coarse_intervals : full_n_;
    // Stop a solve once φ is an order of magnitude inside the tolerance.
    floor_ = 0.5 * std::pow(0.1 * c.phi_tolerance, 2);
    if (c.solve.optimizer.cost_floor > 0.0) floor_ = c.solve.optimizer.cost_floor;
  }

  SweepOutcome run() {
    if (c_.strategy == SweepStrategy::kGrid) run_grid();
    else run_thesis();
    out_.tasks = std::move(results_);
    return std::move(out_);
  }

 private:
  // ---- tasks and rounds --------------------------------------------------------

  TauTask task(double tau, int intervals, std::vector<std::string> starts,
               std::vector<WarmStart> warm = {}) {
    return TauTask{next_id_++, round_, tau, intervals, std::move(starts), std::move(warm)};
  }

  WarmStart warm_from(int result_index) const {
    const TauResult& r = results_[result_index];
    std::ostringstream name;
    name << "warm:tau=" << format_number(r.tau);
    return WarmStart{name.str(), r.u, r.intervals};
  }

  // ---- one task = several starting controls, each its own work item -----------

  // One starting control's solve.
  struct StartOutcome {
    bool ran = false;  // false: skipped, an earlier start of the task had reached
    std::string name;
    TerminalSolution solution;
    std::string error;  // why the cost is not finite
    double wall_seconds = 0.0, cpu_seconds = 0.0;
  };

  TerminalProblem problem_for(const TauTask& t) const {
    TerminalProblemData d = base_->data();
    d.grid.tau = t.tau;
    d.grid.intervals = t.intervals;
    return TerminalProblem(d);
  }

  TerminalSolveOptions options_for(const TauTask& t) const {
    TerminalSolveOptions options = c_.solve;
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

  // The task's starting controls in order: (kind, index into t.warm for "warm").
  static std::vector<std::pair<std::string, int>> start_list(const TauTask& t) {
    std::vector<std::pair<std::string, int>> list;
    for (const auto& kind : t.starts) {
      if (kind != "warm") {
        list.emplace_back(kind, -1);
        continue;
      }
      for (std::size_t w = 0; w < t.warm.size(); ++w) list.emplace_back("warm", static_cast<int>(w));
    }
    if (list.empty()) list.emplace_back("zero", -1);
    return list;
  }

  StartOutcome solve_start(const TauTask& t, const std::pair<std::string, int>& start, Rk4Workspace& ws) const {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    StartOutcome o;
    o.ran = true;
    o.name = start.second >= 0 ? t.warm[start.second].name : start.first;
    o.solution.cost = std::numeric_limits<double>::infinity();
    try {
      const TerminalProblem problem = problem_for(t);
      std::vector<double> u0 =
          start.second >= 0 ? resample_control(t.warm[start.second].u, t.warm[start.second].intervals, t.intervals,
                                               problem.num_controls())
                            : starting_control(problem, start.first);
      o.solution = solve_terminal(problem, std::move(u0), options_for(t), ws);
      if (!std::isfinite(o.solution.cost))
        o.error = o.solution.summary.message.empty() ? "non-finite cost" : o.solution.summary.message;
    } catch (const std::exception& e) {
      o.solution.cost = std::numeric_limits<double>::infinity();
      o.error = e.what();
    }
    o.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    o.cpu_seconds = thread_cpu_seconds() - cpu0;
    return o;
  }

  // The task's result from its starts' outcomes: the first start that reaches the
  // floor, or else the least J (ties keep the earlier start). Starts after the
  // first that reached do not count, whether they ran or not, so the result is
  // the one a sequential run over the starts gives, whatever the thread count.
  TauResult finish(const TauTask& t, const std::vector<StartOutcome>& starts, Rk4Workspace& ws) const {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = thread_cpu_seconds();
    TauResult r;
    r.id = t.id;
    r.round = t.round;
    r.tau = t.tau;
    r.intervals = t.intervals;
    for (const StartOutcome& o : starts) {
      r.wall_seconds += o.wall_seconds;
      r.cpu_seconds += o.cpu_seconds;
    }
    try {
      bool have = false;
      std::string failures;
      for (const StartOutcome& o : starts) {
        if (!o.ran) continue;  // (only after the start that reached, where the loop has stopped)
        const TerminalSolution& s = o.solution;
        r.iterations += s.summary.iterations;
        r.evaluations += s.summary.evaluations();
        if (!std::isfinite(s.cost)) {
          failures += (failures.empty() ? "" : "; ") + o.name + ": " + o.error;
          continue;
        }
        if (!have || s.cost < r.J) {
          have = true;
          r.J = s.cost;
          r.u = s.u;
          r.reason = s.summary.reason;
          r.best_start = o.name;
        }
        if (r.J <= floor_) break;  // no later start can matter
      }
      const TerminalProblem problem = problem_for(t);
      // A near miss is where the classification of τ is decided, and where the
      // optimisers' absolute cost-change test stops too early (J is tiny): continue
      // from the best start to a relative tolerance before calling τ unreached.
      if (have && t.polish_scale == 0.0 && r.J > floor_ &&
          std::sqrt(2.0 * r.J) < kNearMiss * c_.phi_tolerance) {
        TerminalSolveOptions tight = options_for(t);
        tight.cost_scale = r.J;
        tight.optimizer.cost_floor = floor_ / r.J;
        tight.optimizer.cost_change_tolerance = kPolishTolerance;
        tight.optimizer.max_evaluations = std::min(tight.optimizer.max_evaluations, 800);
        const TerminalSolution s = solve_terminal(problem, r.u, tight, ws);
        r.iterations += s.summary.iterations;
        r.evaluations += s.summary.evaluations();
        if (std::isfinite(s.cost) && s.cost < r.J) {
          r.J = s.cost;
          r.u = s.u;
          r.reason = s.summary.reason;
          r.best_start += "+polish";
        }
      }
      if (!have) {
        r.failed = true;
        r.status = "failed: " + failures;
      } else {
        r.phi = std::sqrt(2.0 * r.J);
        r.reached = r.phi <= c_.phi_tolerance;
        // "ok" only for a converged stop; a limit or a failed line search still
        // leaves a usable control, but says so.
        r.status = std::string(is_converged(r.reason) ? "ok: " : "stopped: ") +
                   std::string(to_string(r.reason));
        problem.cost(r.u.data(), ws);
        const int n = problem.num_states();
        const double* xf = ws.nodes.data() + static_cast<std::size_t>(problem.grid().steps()) * n;
        r.final_state.assign(xf, xf + n);
      }
    } catch (const std::exception& e) {
      r.failed = true;
      r.status = std::string("failed: ") + e.what();
    }
    if (r.status.size() > kMaxStatusLength) r.status.resize(kMaxStatusLength);
    r.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    r.cpu_seconds += thread_cpu_seconds() - cpu0;
    return r;
  }

  // A task already done by an interrupted run, or null. The plan is a function of
  // earlier results only, so a replay asks for the same ids with the same τ and N.
  const TauResult* cached(const TauTask& t) const {
    const auto it = cache_.find(t.id);
    if (it == cache_.end()) return nullptr;
    const TauResult& r = *it->second;
    if (r.tau != t.tau || r.intervals != t.intervals || r.round != t.round)
      throw InputError("cannot resume: stored task " + std::to_string(t.id) + " (tau = " +
                       format_number(r.tau) + ", N = " + std::to_string(r.intervals) +
                       ") is not the task this spec plans (tau = " + format_number(t.tau) +
                       ", N = " + std::to_string(t.intervals) + ")");
    return &r;
  }

  // Solves a round's tasks concurrently; returns their indices in results_. The
  // work items are (task, starting control) pairs, every task's first start before
  // any task's second, so that a round of few tasks still keeps every thread busy,
  // and a later start is mostly begun after an earlier one of its task is known to
  // have reached (it is then skipped). The thread finishing a task's last item
  // assembles the task's result and hands it to the sink.
  std::vector<int> run_round(const std::vector<TauTask>& tasks) {
    const int count = static_cast<int>(tasks.size());
    std::vector<TauResult> done(count);
    std::vector<char> is_cached(count, 0);
    std::vector<std::vector<std::pair<std::string, int>>> lists(count);
    std::vector<std::vector<StartOutcome>> outcomes(count);
    auto first_reached = std::make_unique<std::atomic<int>[]>(count);
    auto remaining = std::make_unique<std::atomic<int>[]>(count);
    std::vector<std::pair<int, int>> items;
    std::size_t most = 0;
    for (int i = 0; i < count; ++i) {
      if (const TauResult* r = cached(tasks[i])) {
        done[i] = *r;
        is_cached[i] = 1;
        continue;
      }
      lists[i] = start_list(tasks[i]);
      outcomes[i].resize(lists[i].size());
      first_reached[i] = std::numeric_limits<int>::max();
      remaining[i] = static_cast<int>(lists[i].size());
      most = std::max(most, lists[i].size());
    }
    for (std::size_t j = 0; j < most; ++j)
      for (int i = 0; i < count; ++i)
        if (!is_cached[i] && j < lists[i].size()) items.emplace_back(i, static_cast<int>(j));
    const int work = static_cast<int>(items.size());
    std::atomic<bool> stopped{false};
#pragma omp parallel num_threads(c_.threads)
    {
      Rk4Workspace ws;  // one per thread: the problems themselves are shared read-only
#pragma omp for schedule(dynamic, 1)
      for (int k = 0; k < work; ++k) {
        if (stopped.load(std::memory_order_relaxed) || (stop_ && stop_())) {
          stopped.store(true, std::memory_order_relaxed);
          continue;  // no exception may leave the parallel region
        }
        const auto [i, j] = items[k];
        if (first_reached[i].load(std::memory_order_acquire) > j) {
          outcomes[i][j] = solve_start(tasks[i], lists[i][j], ws);
          if (outcomes[i][j].solution.cost <= floor_) {
            int seen = first_reached[i].load(std::memory_order_relaxed);
            while (j < seen && !first_reached[i].compare_exchange_weak(seen, j, std::memory_order_acq_rel)) {
            }
          }
        }
        // The last item of task i: every outcome of i is written (acq_rel orders them).
        if (remaining[i].fetch_sub(1, std::memory_order_acq_rel) == 1) {
          done[i] = finish(tasks[i], outcomes[i], ws);
          if (sink_) {
#pragma omp critical(attain_task_sink)
            sink_(done[i]);
          }
        }
      }
    }
    if (stopped) throw RunStopped("the sweep was stopped after " + std::to_string(results_.size()) + " earlier tasks");
    std::vector<int> idx;
    for (auto& r : done) {
      idx.push_back(static_cast<int>(results_.size()));
      results_.push_back(std::move(r));
    }
    ++round_;
    return idx;
  }

  int run_one(TauTask t) { return run_round({std::move(t)}).front(); }

  // Re-solves task `i` from its own solution to a tight relative tolerance; returns
  // the new task's index. The classification of τ's is not revisited.
  int polish(int i) {
    if (i < 0 || results_[i].failed) return i;
    if (results_[i].phi < kNearMiss * c_.phi_tolerance) return i;  // polished in its own task
    TauTask t = task(results_[i].tau, results_[i].intervals, {"warm"}, {warm_from(i)});
    t.polish_scale = std::max(results_[i].J, floor_);
    const int p = run_one(std::move(t));
    if (results_[p].failed || results_[p].J > results_[i].J) return i;
    return p;
  }

  // ---- the grid strategy -------------------------------------------------------

  void run_grid() {
    std::vector<TauTask> grid;
    for (int i = 0; i < c_.points; ++i) {
      const double tau = i + 1 == c_.points
                             ? c_.tau_max
                             : c_.tau_min + i * (c_.tau_max - c_.tau_min) / (c_.points - 1);
      grid.push_back(task(tau, coarse_n_, c_.grid_starts));
    }
    const std::vector<int> g = run_round(grid);
    int first = -1;
    for (int i = 0; i < c_.points; ++i)
      if (results_[g[i]].reached) {
        first = i;
        break;
      }
    if (first >= 0) refine_reached(g, first);
    else refine_minimum(g);
  }

  // Bracket [g[lo], g[hi]] on the grid, then verify both ends at full N (moving
  // the bracket if the coarse grid misled), then k-section to refine_to. The first
  // k-section round runs beside the verification, placed by the coarse grid's φ and
  // warm-started from its controls: one synchronisation fewer, and a round with
  // more tasks than threads. Its results count only when the coarse bracket holds.
  void refine_reached(const std::vector<int>& g, int first) {
    int lo = first - 1, hi = first;
    const int below = lo >= 1 ? g[lo - 1] : -1;  // an unreached τ below the bracket, for the secant
    auto full = [&](int grid_index, std::vector<WarmStart> extra) {
      std::vector<WarmStart> w{warm_from(g[grid_index])};
      for (auto& e : extra) w.push_back(std::move(e));
      std::vector<std::string> starts{"warm"};
      starts.insert(starts.end(), c_.refine_starts.begin(), c_.refine_starts.end());
      starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
      return task(results_[g[grid_index]].tau, full_n_, starts, std::move(w));
    };
    int a = -1, b = -1;  // result indices of the verified bracket ends (a = -1: none below)
    std::vector<int> early;  // the first k-section round, when it ran beside the verification
    if (coarse_n_ == full_n_) {
      a = lo >= 0 ? g[lo] : -1;
      b = g[hi];
    } else {
      std::vector<TauTask> verify{full(hi, {})};
      if (lo >= 0) {
        verify.push_back(full(lo, {}));
        if (results_[g[hi]].tau - results_[g[lo]].tau > c_.refine_to)
          for (TauTask& t : ksection_round(g[lo], below, g[hi], true)) verify.push_back(std::move(t));
      }
      std::vector<int> v = run_round(verify);
      b = v[0];
      a = lo >= 0 ? v[1] : -1;
      early.assign(v.begin() + std::min<std::ptrdiff_t>(2, v.size()), v.end());
      // The early points count whenever the lower end stays unreached at full N and
      // something in (τ_a, τ_b] reaches: the upper end, or else an early point
      // (narrow() then makes the first that reached the new upper end).
      const bool inside_reaches =
          results_[b].reached || std::any_of(early.begin(), early.end(), [&](int i) { return results_[i].reached; });
      if (a < 0 || results_[a].reached || !inside_reaches) early.clear();
      // Move right while the upper end does not reach at full N (and no early point did) …
      while (early.empty() && !results_[b].reached && hi + 1 < c_.points) {
        a = b;
        ++hi;
        b = run_one(full(hi, {warm_from(a)}));
      }
      // … and left while the lower end does.
      while (a >= 0 && results_[a].reached) {
        b = a;
        --lo;
        a = lo >= 0 ? run_one(full(lo, {warm_from(b)})) : -1;
      }
      if (early.empty() && !results_[b].reached) {
        out_.message = "the target is reached on the coarse grid (N = " + std::to_string(coarse_n_) +
                       ") but not at full resolution (N = " + std::to_string(full_n_) +
                       ") on [tau_min, tau_max]";
        finish_not_reached();
        return;
      }
    }
    if (a < 0) {
      out_.reached = true;
      out_.tau_star = results_[b].tau;
      out_.bracket_hi = out_.tau_star;
      out_.optimal_task = b;
      out_.message = "the target is already reached at tau_min = " + format_number(c_.tau_min) +
                     ": tau* ≤ tau_min; lower tau_min to locate it";
      finish_phi_min();
      return;
    }
    int prev = lo >= 1 ? g[lo - 1] : -1;
    bool guided = true;
    if (!early.empty()) guided = narrow(early, a, b, prev);
    ksection_reached(a, b, prev, guided);
  }

  // One k-section round's tasks inside (τ_a, τ_b), warm-started from both ends.
  std::vector<TauTask> ksection_round(int a, int prev, int b, bool guided) {
    std::vector<TauTask> round;
    for (double tau : ksection_points(a, prev, b, guided)) {
      std::vector<std::string> starts{"warm"};
      for (const auto& s : c_.refine_starts)
        if (s != "warm") starts.push_back(s);
      // Both ends warm-start, the reached one first (a solve that reaches stops
      // there). One start alone is not enough: the problem is not convex, and
      // measured on the cylindrical robot, b's control compressed in time missed
      // points that a's control stretched in time reached (τ* off by 1e-3).
      round.push_back(task(tau, full_n_, starts, {warm_from(b), warm_from(a)}));
    }
    return round;
  }

  // The bracket [a, b] after a k-section round r (ascending τ inside it): b becomes
  // the first point that reaches, a the last one before it. Returns whether the
  // round narrowed it as a round should (else the next one goes uniform).
  bool narrow(const std::vector<int>& r, int& a, int& b, int& prev) const {
    const double width = results_[b].tau - results_[a].tau;
    int new_a = a, new_b = b, new_prev = prev;
    for (int idx : r) {
      if (results_[idx].reached) {
        new_b = idx;
        break;
      }
      new_prev = new_a;
      new_a = idx;
    }
    a = new_a;
    b = new_b;
    prev = new_prev;
    return results_[b].tau - results_[a].tau <= width / (c_.refine_points + 1);
  }

  // τ's for one k-section round inside (τ_a, τ_b). With a secant estimate of where
  // φ crosses the tolerance (through a and the unreached point `prev` before it) the
  // points cluster around the estimate, kGuidedShrink times closer than uniform
  // spacing; without one (or after a round that missed) they are uniform.
  std::vector<double> ksection_points(int a, int prev, int b, bool guided) const {
    const int p = c_.refine_points;
    const double ta = results_[a].tau, tb = results_[b].tau, w = tb - ta;
    std::vector<double> taus;
    if (guided && prev >= 0) {
      const double fa = results_[a].phi, fp = results_[prev].phi, tp = results_[prev].tau;
      if (tp < ta && fp > fa && fa > c_.phi_tolerance) {
        const double slope = (fp - fa) / (ta - tp);
        const double h = w / (p + 1) / kGuidedShrink;
        const double half = 0.5 * (p + 1) * h;
        const double guess = std::clamp(ta + (fa - c_.phi_tolerance) / slope, ta + half, tb - half);
        for (int j = 1; j <= p; ++j) taus.push_back(guess + (j - 0.5 * (p + 1)) * h);
        return taus;
      }
    }
    for (int j = 1; j <= p; ++j) taus.push_back(ta + j * w / (p + 1));
    return taus;
  }

  // prev: an unreached τ below a (or -1), for the secant estimate.
  void ksection_reached(int a, int b, int prev = -1, bool guided = true) {
    while (results_[b].tau - results_[a].tau > c_.refine_to) {
      const std::vector<int> r = run_round(ksection_round(a, prev, b, guided));
      // A guided round that missed the crossing leaves a wide bracket: go uniform once.
      guided = narrow(r, a, b, prev);
    }
    finish_reached(a, b);
  }

  // The final bracket [a, b]: φ(a) > tol ≥ φ(b), b − a ≤ refine_to.
  void finish_reached(int a, int b) {
    out_.reached = true;
    out_.tau_star = results_[b].tau;
    out_.bracket_lo = results_[a].tau;
    out_.bracket_hi = results_[b].tau;
    out_.optimal_task = b;
    out_.bracket_lo_task = polish(a);
    std::ostringstream msg;
    msg << "the target is reached: tau* = " << format_number(out_.tau_star) << " (phi ≤ "
        << format_number(c_.phi_tolerance) << " first in [" << format_number(out_.bracket_lo) << ", "
        << format_number(out_.bracket_hi) << "])";
    if (results_[out_.bracket_lo_task].reached)
      msg << "; polishing the lower end reached the target too, so tau* may be below "
          << format_number(out_.bracket_lo);
    out_.message = msg.str();
    finish_phi_min();
  }

  // φ never reaches the tolerance on the grid: refine its first minimum at full N.
  void refine_minimum(const std::vector<int>& g) {
    int best = 0;
    for (int i = 1; i < c_.points; ++i)
      if (results_[g[i]].phi < results_[g[best]].phi) best = i;
    double lo = results_[g[std::max(best - 1, 0)]].tau;
    double hi = results_[g[std::min(best + 1, c_.points - 1)]].tau;
    std::vector<WarmStart> warm{warm_from(g[best])};
    std::vector<std::string> starts{"warm"};
    for (const auto& s : c_.grid_starts) starts.push_back(s);
    bool first_round = true;
    int best_idx = -1;
    while (first_round || hi - lo > c_.refine_to) {
      std::vector<TauTask> round;
      const int p = c_.refine_points;
      for (int j = first_round ? 0 : 1; j <= (first_round ? p + 1 : p); ++j)
        round.push_back(task(lo + j * (hi - lo) / (p + 1), full_n_, starts, warm));
      const std::vector<int> r = run_round(round);
      for (int idx : r)
        if (!results_[idx].failed && (best_idx < 0 || results_[idx].phi < results_[best_idx].phi ||
                                      (results_[idx].phi == results_[best_idx].phi &&
                                       results_[idx].tau < results_[best_idx].tau)))
          best_idx = idx;
      if (best_idx < 0) break;
      const double step = (hi - lo) / (p + 1);
      const double center = results_[best_idx].tau;
      lo = std::max(c_.tau_min, center - step);
      hi = std::min(c_.tau_max, center + step);
      warm = {warm_from(best_idx)};
      starts = {"warm"};
      first_round = false;
    }
    std::ostringstream msg;
    msg << "the target is not reached on [tau_min, tau_max] = [" << format_number(c_.tau_min) << ", "
        << format_number(c_.tau_max) << "]";
    out_.message = msg.str();
    finish_not_reached();
  }

  void finish_not_reached() {
    out_.reached = false;
    finish_phi_min();
    if (out_.optimal_task >= 0) {
      out_.optimal_task = polish(out_.optimal_task);
      out_.phi_min = std::min(out_.phi_min, results_[out_.optimal_task].phi);
    }
    std::ostringstream msg;
    msg << out_.message << ": the nearest approach is m0 = " << format_number(out_.phi_min)
        << " at tau0 = " << format_number(out_.tau_at_phi_min);
    out_.message = msg.str();
  }

  // m0 and τ0 over every full-resolution evaluation (the grid's when it is at full N).
  void finish_phi_min() {
    int best = -1;
    for (int i = 0; i < static_cast<int>(results_.size()); ++i) {
      const TauResult& r = results_[i];
      if (r.failed || r.intervals != full_n_) continue;
      if (best < 0 || r.phi < results_[best].phi ||
          (r.phi == results_[best].phi && r.tau < results_[best].tau))
        best = i;
    }
    if (best < 0) {  // only coarse results
      for (int i = 0; i < static_cast<int>(results_.size()); ++i)
        if (!results_[i].failed && (best < 0 || results_[i].phi < results_[best].phi)) best = i;
    }
    if (best < 0) {
      out_.message += " (every terminal problem failed)";
      return;
    }
    out_.phi_min = results_[best].phi;
    out_.tau_at_phi_min = results_[best].tau;
    if (!out_.reached) out_.optimal_task = best;
  }

  // ---- the thesis's sequential search (Step 7) ---------------------------------

  void run_thesis() {
    const double delta = (c_.tau_max - c_.tau_min) / (c_.points - 1);
    int cur = run_one(task(c_.tau_min, full_n_, c_.grid_starts));
    if (results_[cur].reached) {
      out_.reached = true;
      out_.tau_star = c_.tau_min;
      out_.bracket_hi = c_.tau_min;
      out_.optimal_task = cur;
      out_.message = "the target is already reached at tau_min = " + format_number(c_.tau_min);
      finish_phi_min();
      return;
    }
    // Step τ forward by Δτ, warm-started from the previous τ, while φ decreases.
    for (int k = 1; k < c_.points; ++k) {
      const double tau = std::min(c_.tau_max, c_.tau_min + k * delta);
      const int next = run_one(task(tau, full_n_, {"warm"}, {warm_from(cur)}));
      if (results_[next].reached) {
        ksection_sequential(cur, next);
        return;
      }
      if (results_[next].phi > results_[cur].phi) break;  // past a local minimum of φ
      cur = next;
    }
    // Not reached: halve Δτ around the best τ (Step 7.i–iii).
    double step = delta;
    while (step > c_.refine_to) {
      step *= 0.5;
      int best = cur;
      for (double tau : {results_[cur].tau - step, results_[cur].tau + step}) {
        if (tau < c_.tau_min || tau > c_.tau_max) continue;
        const int r = run_one(task(tau, full_n_, {"warm"}, {warm_from(cur)}));
        if (results_[r].phi < results_[best].phi) best = r;
      }
      cur = best;
    }
    out_.message = "the target is not reached on [tau_min, tau_max] = [" + format_number(c_.tau_min) +
                   ", " + format_number(c_.tau_max) + "]";
    finish_not_reached();
  }

  // Sequential bisection of [a, b] (φ(a) > tol ≥ φ(b)), one τ at a time.
  void ksection_sequential(int a, int b) {
    while (results_[b].tau - results_[a].tau > c_.refine_to) {
      const double mid = 0.5 * (results_[a].tau + results_[b].tau);
      const int r = run_one(task(mid, full_n_, {"warm"}, {warm_from(b), warm_from(a)}));
      if (results_[r].reached) b = r;
      else a = r;
    }
    finish_reached(a, b);
  }

  const TimeSweepConfig& c_;
  const TaskSink& sink_;
  const StopRequest& stop_;
  std::unique_ptr<TerminalProblem> base_;
  int full_n_ = 0, coarse_n_ = 0;
  double floor_ = 0.0;
  int next_id_ = 0;
  int round_ = 0;
  std::vector<TauResult> results_;
  std::map<int, const TauResult*> cache_;
  SweepOutcome out_;
};

}  // namespace

SweepOutcome run_time_sweep(const TimeSweepConfig& config, const TaskSink& sink,
                            const ResumeCache* resume, const StopRequest& stop) {
  config.validate();
  SweepRunner runner(config, sink, resume, stop);
  return runner.run();
}

}  // namespace attain
