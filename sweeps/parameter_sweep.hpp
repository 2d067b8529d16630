// The parameter sweep (thesis Remark 3.1: "for a given set of masses one has to
// compute the control policies for each mass separately and store them"): the
// time-optimal sweep at every point of a grid over model parameters, x0 and the
// target. Each grid point's sweep is the single sweep of its values, task for
// task and number for number; what is shared is the pool: the rounds of all the
// grid points under way are solved as one round of the executor, so no thread
// waits while one point finishes its refinement, and over MPI ranks the same way.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sweeps/parameter_sweep/parameter_grid.hpp"
#include "sweeps/parameter_sweep/policy.hpp"
#include "sweeps/time_sweep.hpp"
#include "sweeps/time_sweep/polish.hpp"

namespace attain {

// One terminal problem of one grid point. TaskRecord::id is the run-wide id (the
// order in which the pooled rounds took the tasks: stable, for the journal and
// --resume); point_task is the id the point's own sweep gave it.
struct PointTauResult : TauResult {
  int point = 0;
  int point_task = 0;
  std::vector<double> values;  // the grid point's swept values (a resume checks them)
};

struct PointOutcome {
  int point = 0;
  // The point's sweep as a single sweep of its values would give it; the tasks'
  // controls are dropped (memory: one control per grid point is kept, in policy),
  // their ids are the point's own.
  SweepOutcome sweep;
  std::vector<int> run_ids;  // the run-wide id of each of sweep.tasks
  PolishResult polish;       // the point's τ* polished and certified (skipped: config.polish off)
  Policy policy;             // the optimal control at τ* (or τ0), its switching structure
};

struct ParameterSweepOutcome {
  std::vector<PointOutcome> points;  // in grid order
  int rounds = 0;                    // pooled rounds
  std::int64_t tasks = 0;
};

using PointSink = std::function<void(const PointTauResult&)>;

// Runs the sweep of every grid point; sink, resume, stop and remote as for
// run_time_sweep (resume rows by run-wide id).
ParameterSweepOutcome run_parameter_sweep(const ParameterSweepConfig& config, const PointSink& sink = {},
                                          const std::vector<PointTauResult>* resume = nullptr,
                                          const StopRequest& stop = {},
                                          campaign::RemoteSolver<PointTauResult>* remote = nullptr);

// What a remote rank does with the pooled tasks it is sent: solves each batch on
// config.base.threads threads, building a grid point's problem the first time one
// of its tasks arrives.
class PointTaskServer {
 public:
  explicit PointTaskServer(const ParameterSweepConfig& config);
  ~PointTaskServer();
  std::vector<PointTauResult> solve(const std::vector<std::string>& packed);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace attain
