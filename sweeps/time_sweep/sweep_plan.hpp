// The state of one time sweep while it runs: the tasks solved so far (indices
// into them are what the strategies pass around), the rounds, and the outcome
// being built. A strategy (grid or thesis) decides which τ's to solve next; the
// plan creates the tasks with stable ids, runs each round on the campaign's
// round executor, and keeps (τ, φ, reached) of every result for the bracket
// arithmetic. The finishing steps (τ* or m0/τ0, the polished bracket end, the
// message) are in outcome.cpp.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sweeps/campaign/round_executor.hpp"
#include "sweeps/time_sweep.hpp"
#include "sweeps/time_sweep/bracket.hpp"
#include "sweeps/time_sweep/tau_task.hpp"

namespace attain::time_sweep {

// How a plan's rounds are solved: by this process's round executor (a single
// sweep: CampaignRounds), or pooled with the rounds of other plans (a parameter
// sweep, whose grid points' sweeps share one pool: sweeps/parameter_sweep). The
// results are those of the tasks alone, so a plan cannot tell the two apart.
class RoundRunner {
 public:
  virtual ~RoundRunner() = default;
  // The tasks' results in task order; throws RunStopped when the run is stopped.
  virtual std::vector<TauResult> run_round(const TauTaskSolver& solver, const std::vector<TauTask>& tasks) = 0;
};

// A single sweep's rounds, on the round executor (sink, resume, stop, MPI ranks).
class CampaignRounds final : public RoundRunner {
 public:
  explicit CampaignRounds(campaign::Campaign<TauResult>::Options options) : campaign_(std::move(options)) {}
  std::vector<TauResult> run_round(const TauTaskSolver& solver, const std::vector<TauTask>& tasks) override {
    return campaign_.run_round(solver, tasks);
  }

 private:
  campaign::Campaign<TauResult> campaign_;
};

class SweepPlan {
 public:
  // `rounds` must outlive the plan.
  SweepPlan(const TimeSweepConfig& config, RoundRunner& rounds);

  [[nodiscard]] const TimeSweepConfig& config() const { return config_; }
  [[nodiscard]] int full_intervals() const { return solver_.full_intervals(); }
  [[nodiscard]] int coarse_intervals() const { return coarse_n_; }
  [[nodiscard]] double floor() const { return solver_.floor(); }

  // A new task of the next round (ids in creation order).
  TauTask task(double tau, int intervals, const std::vector<std::string>& starts, std::vector<WarmStart> warm = {});
  // Result i's control as a warm start for another τ.
  [[nodiscard]] WarmStart warm_from(int i) const;

  // Solves the tasks as one round; returns their result indices.
  std::vector<int> run_round(const std::vector<TauTask>& tasks);
  int run_one(TauTask t) { return run_round({std::move(t)}).front(); }

  [[nodiscard]] const TauResult& result(int i) const { return results_[i]; }
  [[nodiscard]] const bracket::TauPoint& point(int i) const { return points_[i]; }
  [[nodiscard]] const std::vector<bracket::TauPoint>& points() const { return points_; }

  // ---- the outcome (outcome.cpp) ----
  // The final bracket [a, b]: φ(a) > tol ≥ φ(b), b − a ≤ refine_to.
  void finish_reached(int a, int b);
  // The target is reached already at the lowest τ tried (task b): τ* ≤ that τ.
  void finish_reached_at_start(int b, std::string message);
  // Not reached: m0 and τ0, polished; `message` says where it was not reached.
  void finish_not_reached(std::string message);
  SweepOutcome take_outcome();

 private:
  // Re-solves result i from its own solution to a tight relative tolerance;
  // returns the better of the two. The classification of τ's is not revisited.
  int polish(int i);
  // m0 and τ0 over every full-resolution result (the grid's when it is at full N).
  void locate_phi_min();

  const TimeSweepConfig& config_;
  TauTaskSolver solver_;
  RoundRunner& rounds_;
  int rounds_done_ = 0;
  int coarse_n_ = 0;
  int next_id_ = 0;
  std::vector<TauResult> results_;
  std::vector<bracket::TauPoint> points_;
  SweepOutcome out_;
};

// How the τ's to solve are chosen: the concurrent grid + k-section, or the
// thesis's sequential Step 7. Each ends by one of the plan's finish_ calls.
class SearchStrategy {
 public:
  virtual ~SearchStrategy() = default;
  virtual void run(SweepPlan& plan) const = 0;
};

std::unique_ptr<SearchStrategy> make_grid_strategy();    // grid_strategy.cpp
std::unique_ptr<SearchStrategy> make_thesis_strategy();  // thesis_strategy.cpp
std::unique_ptr<SearchStrategy> make_strategy(SweepStrategy s);

// One whole sweep of `config` on `rounds`: the plan, its strategy and the outcome.
SweepOutcome run_plan(const TimeSweepConfig& config, RoundRunner& rounds);

}  // namespace attain::time_sweep
