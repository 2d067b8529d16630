// One τ's terminal problem as a campaign task: its inputs (τ, N, the starting
// controls), and the solver that turns a task into a TauResult — a pure function
// of the task, whatever thread runs it. Each starting control is one part of the
// task (a work item of the round executor); the task's result is the first start
// that reaches the cost floor, or else the least J, then the near-miss polish.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/integrators/rk4.hpp"
#include "engine/problems/terminal_solve.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::time_sweep {

struct WarmStart {
  std::string name;  // e.g. "warm:tau=1.16"
  std::vector<double> u;
  int intervals = 0;
};

struct StartChoice {
  std::string kind;     // a fixed pattern ("zero", "bang_up_down", ...) or "warm"
  int warm_index = -1;  // into TauTask::warm for "warm"
};

struct TauTask {
  int id = 0;
  int round = 0;
  double tau = 0.0;
  int intervals = 0;
  std::vector<StartChoice> starts;  // the parts, in order
  std::vector<WarmStart> warm;
  double polish_scale = 0.0;  // > 0: a polishing solve, J measured in these units
};

// A task as bytes, for another MPI rank, and back.
std::string pack_tau_task(const TauTask& t);
TauTask unpack_tau_task(const std::string& bytes);

// The task's starting controls in order: every kind as listed, "warm" expanded to
// each warm start (none: "zero").
TauTask make_tau_task(int id, int round, double tau, int intervals, const std::vector<std::string>& kinds,
                      std::vector<WarmStart> warm);

// One starting control's solve.
struct StartOutcome {
  std::string name;
  TerminalSolution solution;
  std::string error;  // why the cost is not finite
};

// φ below this many tolerances counts as a near miss, solved to a relative tolerance.
inline constexpr double kNearMiss = 30.0;

class TauTaskSolver {
 public:
  using Task = TauTask;
  using Part = StartOutcome;
  using Result = TauResult;
  using Scratch = Rk4Workspace;

  // Validates the problem once (InputError).
  explicit TauTaskSolver(const TimeSweepConfig& config);

  [[nodiscard]] int task_id(const TauTask& t) const { return t.id; }
  [[nodiscard]] std::string pack_task(const TauTask& t) const { return pack_tau_task(t); }
  [[nodiscard]] int parts(const TauTask& t) const { return static_cast<int>(t.starts.size()); }
  [[nodiscard]] Rk4Workspace make_scratch() const { return {}; }
  [[nodiscard]] StartOutcome solve_part(const TauTask& t, int part, Rk4Workspace& ws) const;
  [[nodiscard]] bool settles(const StartOutcome& o) const { return o.solution.cost <= floor_; }
  [[nodiscard]] TauResult assemble(const TauTask& t, std::vector<std::optional<StartOutcome>>& starts,
                                   Rk4Workspace& ws) const;
  // The plan is a function of earlier results only, so a replay asks for the same
  // ids with the same τ, N and round.
  void check_resumed(const TauTask& t, const TauResult& r) const;

  // J at which a solve stops: φ an order of magnitude inside the tolerance.
  [[nodiscard]] double floor() const { return floor_; }
  [[nodiscard]] int full_intervals() const { return full_n_; }

 private:
  [[nodiscard]] TerminalProblem problem_for(const TauTask& t) const;
  [[nodiscard]] TerminalSolveOptions options_for(const TauTask& t) const;

  const TimeSweepConfig& config_;
  std::unique_ptr<TerminalProblem> base_;
  int full_n_ = 0;
  double floor_ = 0.0;
};

}  // namespace attain::time_sweep
