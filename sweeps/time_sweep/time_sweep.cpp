// The time sweep's entry point and its options. The pieces: tau_task (one τ's
// terminal problem as a campaign task), bracket (the k-section arithmetic on
// plain data), sweep_plan and outcome (the run's state and how it ends), and the
// two search strategies.
#include "sweeps/time_sweep.hpp"

#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/time_sweep/starting_controls.hpp"
#include "sweeps/time_sweep/sweep_plan.hpp"

namespace attain {

std::string_view to_string(SweepStrategy s) { return s == SweepStrategy::kGrid ? "grid" : "thesis"; }

SweepStrategy parse_sweep_strategy(const std::string& name, const std::string& field) {
  return parse_choice<SweepStrategy>(field, name, {{"grid", SweepStrategy::kGrid}, {"thesis", SweepStrategy::kThesis}});
}

void TimeSweepConfig::validate() const {
  auto positive = [](double v, const char* field) {
    if (!std::isfinite(v) || v <= 0.0) throw InputError(field, format_number(v) + " must be positive and finite");
  };
  if (problem.grid.intervals < 1)
    throw InputError("controls.intervals", std::to_string(problem.grid.intervals) + " must be at least 1");
  if (problem.grid.steps_per_interval < 1)
    throw InputError("controls.steps_per_interval",
                     std::to_string(problem.grid.steps_per_interval) + " must be at least 1");
  positive(tau_min, "sweep.tau_min");
  positive(tau_max, "sweep.tau_max");
  if (tau_min >= tau_max)
    throw InputError("sweep.tau_min", format_number(tau_min) + " must be below tau_max = " + format_number(tau_max));
  if (points < 2) throw InputError("sweep.points", std::to_string(points) + " must be at least 2");
  positive(phi_tolerance, "sweep.phi_tolerance");
  positive(refine_to, "sweep.refine_to");
  // A bracket narrower than this is not narrower in floating point: the k-section
  // would never end.
  const double resolvable = 1e-12 * tau_max;
  if (refine_to < resolvable)
    throw InputError("sweep.refine_to", format_number(refine_to) + " is finer than a double resolves at tau_max = " +
                                            format_number(tau_max) + ": at least " + format_number(resolvable));
  if (refine_points < 1) throw InputError("sweep.refine_points", std::to_string(refine_points) + " must be at least 1");
  if (coarse_intervals < 0 || coarse_intervals > problem.grid.intervals)
    throw InputError("sweep.coarse_intervals",
                     std::to_string(coarse_intervals) +
                         " must be between 0 (off) and controls.intervals = " + std::to_string(problem.grid.intervals));
  if (coarse_intervals > 0 && problem.grid.intervals % coarse_intervals != 0)
    throw InputError("sweep.coarse_intervals", std::to_string(coarse_intervals) + " must divide controls.intervals = " +
                                                   std::to_string(problem.grid.intervals) +
                                                   " (so that coarse controls resample exactly)");
  if (threads < 1) throw InputError("threads", std::to_string(threads) + " must be at least 1");
  validate_start_kinds(grid_starts, "solver.starts");
  validate_start_kinds(refine_starts, "solver.refine_starts");
  solve.optimizer.validate("solver");
}

struct TauTaskServer::State {
  explicit State(const TimeSweepConfig& c) : solver(c), campaign({c.threads, {}, nullptr, {}, nullptr, true}) {}
  time_sweep::TauTaskSolver solver;
  campaign::Campaign<TauResult> campaign;
};

TauTaskServer::TauTaskServer(const TimeSweepConfig& config) : state_(std::make_unique<State>(config)) {}
TauTaskServer::~TauTaskServer() = default;

std::vector<TauResult> TauTaskServer::solve(const std::vector<std::string>& packed) {
  std::vector<time_sweep::TauTask> tasks;
  for (const std::string& p : packed) tasks.push_back(time_sweep::unpack_tau_task(p));
  return state_->campaign.run_round(state_->solver, tasks);
}

int default_coarse_intervals(int intervals) {
  if (intervals < 200) return 0;
  for (int d = intervals / 10; d >= 20; --d)
    if (intervals % d == 0) return d;
  return 0;
}

SweepOutcome run_time_sweep(const TimeSweepConfig& config, const TaskSink& sink, const ResumeCache* resume,
                            const StopRequest& stop, campaign::RemoteSolver<TauResult>* remote) {
  config.validate();
  time_sweep::CampaignRounds rounds({config.threads, sink, resume, stop, remote});
  return time_sweep::run_plan(config, rounds);
}

}  // namespace attain
