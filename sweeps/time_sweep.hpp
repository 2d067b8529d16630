// The time-optimal sweep: terminal problems over a grid of final times τ, solved
// concurrently, φ(τ) = √(2 J*(τ)) mapped, and the first τ with φ ≤ tolerance
// (τ*) bracketed and refined by rounds of concurrent k-section. When φ never
// reaches the tolerance, the first minimiser τ0 of φ and m0 = φ(τ0) are located
// instead (thesis §2.3). A sweep is a sequence of rounds; each round is a list
// of independent tasks with stable ids, solved on the thread pool.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/problems/terminal_solve.hpp"
#include "sweeps/campaign/task_status.hpp"

namespace attain::campaign {
template <class Result>
class RemoteSolver;
}

namespace attain {

enum class SweepStrategy { kGrid, kThesis };
std::string_view to_string(SweepStrategy s);
// "grid" | "thesis"; InputError naming `field` and the allowed values otherwise.
SweepStrategy parse_sweep_strategy(const std::string& name, const std::string& field = "sweep.strategy");

struct TimeSweepConfig {
  TerminalProblemData problem;  // at full resolution N; grid.tau is ignored
  double tau_min = 0.0;
  double tau_max = 0.0;
  int points = 64;
  double phi_tolerance = 1e-4;
  double refine_to = 1e-4;
  int coarse_intervals = 0;  // N of the grid round; 0: the full N
  int refine_points = 4;     // τ's per k-section round (fixed: not the thread count)
  std::vector<std::string> grid_starts{"zero", "bang_up_down", "bang_down_up"};
  std::vector<std::string> refine_starts{"warm"};
  TerminalSolveOptions solve;
  SweepStrategy strategy = SweepStrategy::kGrid;
  int threads = 1;

  // Checks every field; throws InputError naming the offending one.
  void validate() const;
};

// One τ's terminal problem, solved: the best over its starting controls. Its
// id, status (ok: converged; stopped: a limit; failed: every start failed
// numerically) and timing are the TaskRecord's.
struct TauResult : TaskRecord {
  int round = 0;  // 0: the grid; then verification and k-section rounds
  double tau = 0.0;
  int intervals = 0;
  double J = std::numeric_limits<double>::quiet_NaN();
  double phi = std::numeric_limits<double>::quiet_NaN();
  bool reached = false;    // φ ≤ tolerance
  std::string best_start;  // which starting control gave the kept solution
  int iterations = 0;      // summed over the starts
  int evaluations = 0;
  std::vector<double> u;            // N·m at `intervals`
  std::vector<double> final_state;  // x(τ)
};

struct SweepOutcome {
  std::vector<TauResult> tasks;  // in id order
  bool reached = false;
  double tau_star = std::numeric_limits<double>::quiet_NaN();
  double bracket_lo = std::numeric_limits<double>::quiet_NaN();      // φ > tol here …
  double bracket_hi = std::numeric_limits<double>::quiet_NaN();      // … and ≤ tol here
  double phi_min = std::numeric_limits<double>::quiet_NaN();         // m0
  double tau_at_phi_min = std::numeric_limits<double>::quiet_NaN();  // τ0
  int optimal_task = -1;                                             // the task at τ* (or τ0), full resolution
  // The unreached end of the final bracket: there J* > 0, so its costate is the
  // terminal problem's (ψ(τ) = W²(x(τ) − x_d) ≠ 0) and the sign check of eqs. 3.2–3.3
  // is meaningful; at τ* itself ψ vanishes with J.
  int bracket_lo_task = -1;
  std::string message;  // plain words: reached or not, and where
};

// Called once per finished task, never concurrently (the single writer).
using TaskSink = std::function<void(const TauResult&)>;

// Results of an interrupted run of the same config, by task id: the plan is
// replayed and these tasks are taken as done (their numbers are kept as stored).
using ResumeCache = std::vector<TauResult>;

// Asked before each terminal problem, from any thread: true stops the run, which
// then throws RunStopped once the problems under way are finished.
using StopRequest = std::function<bool()>;

// remote: solve the tasks on other MPI ranks (io/mpi) instead of these threads.
SweepOutcome run_time_sweep(const TimeSweepConfig& config, const TaskSink& sink = {},
                            const ResumeCache* resume = nullptr, const StopRequest& stop = {},
                            campaign::RemoteSolver<TauResult>* remote = nullptr);

// What a remote rank does with the tasks it is sent (packed by the coordinator's
// run_time_sweep): solves each batch as one round on config.threads threads,
// keeping its problem and per-thread memory from batch to batch.
class TauTaskServer {
 public:
  explicit TauTaskServer(const TimeSweepConfig& config);
  ~TauTaskServer();
  std::vector<TauResult> solve(const std::vector<std::string>& packed);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The grid round's N when the spec gives none: the largest divisor of N up to N/10
// (at least 20), or 0 (off) for small N.
int default_coarse_intervals(int intervals);

}  // namespace attain
