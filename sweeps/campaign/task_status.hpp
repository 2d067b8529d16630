// What became of one task of a campaign (a terminal problem at one τ, an
// identification start): one typed status for every kind of task, so that the
// journal, the results file, `attain show` and the plots classify rows by the
// same three kinds instead of by the words of a status text.
#pragma once

#include <cstddef>
#include <string>

#include "engine/optim/optimizer.hpp"
#include "sweeps/campaign/task_trace.hpp"

namespace attain {

enum class TaskKind {
  kOk,       // converged: a (local) minimum, or the cost floor reached
  kStopped,  // a limit ended the solve (iterations, evaluations, line search): usable, but said so
  kFailed,   // no finite result (the integration blew up, the model left its domain, ...)
};

// Longest status text kept (the journal holds it in fixed-width fields).
inline constexpr std::size_t kMaxStatusLength = 500;

struct TaskStatus {
  TaskKind kind = TaskKind::kFailed;
  StopReason reason = StopReason::kNumericalFailure;  // the optimiser's, for every kind
  std::string message;                                // why, for a failed task

  // A solve that ended for `reason` with a finite result: ok when converged, else stopped.
  static TaskStatus finished(StopReason reason);
  static TaskStatus failure(std::string why, StopReason reason = StopReason::kNumericalFailure);

  [[nodiscard]] bool failed() const { return kind == TaskKind::kFailed; }
  // "ok: cost floor", "stopped: iteration limit" or "failed: <why>", at most
  // kMaxStatusLength characters: what the results files keep as `status`.
  [[nodiscard]] std::string text() const;
  // The status back from what a file keeps: the failed flag, the stop reason and the text.
  static TaskStatus from_record(bool failed, int stop_reason, const std::string& text);
};

// What every task's result carries besides its own numbers.
struct TaskRecord {
  int id = 0;  // stable: the order in which the plan created the task
  TaskStatus status;
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;  // thread CPU time
  TaskTrace trace;           // per iteration, unless the run was asked for none
};

}  // namespace attain
