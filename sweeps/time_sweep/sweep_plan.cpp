#include "sweeps/time_sweep/sweep_plan.hpp"

#include <sstream>

#include "engine/validate.hpp"

namespace attain::time_sweep {

SweepPlan::SweepPlan(const TimeSweepConfig& config, RoundRunner& rounds)
    : config_(config), solver_(config), rounds_(rounds) {
  coarse_n_ = config.coarse_intervals > 0 ? config.coarse_intervals : solver_.full_intervals();
}

TauTask SweepPlan::task(double tau, int intervals, const std::vector<std::string>& starts,
                        std::vector<WarmStart> warm) {
  return make_tau_task(next_id_++, rounds_done_, tau, intervals, starts, std::move(warm));
}

WarmStart SweepPlan::warm_from(int i) const {
  const TauResult& r = results_[i];
  std::ostringstream name;
  name << "warm:tau=" << format_number(r.tau);
  return WarmStart{name.str(), r.u, r.intervals};
}

std::vector<int> SweepPlan::run_round(const std::vector<TauTask>& tasks) {
  std::vector<TauResult> done = rounds_.run_round(solver_, tasks);
  ++rounds_done_;
  std::vector<int> idx;
  for (TauResult& r : done) {
    idx.push_back(static_cast<int>(results_.size()));
    points_.push_back({r.tau, r.phi, r.reached, r.status.failed()});
    results_.push_back(std::move(r));
  }
  return idx;
}

std::unique_ptr<SearchStrategy> make_strategy(SweepStrategy s) {
  return s == SweepStrategy::kThesis ? make_thesis_strategy() : make_grid_strategy();
}

SweepOutcome run_plan(const TimeSweepConfig& config, RoundRunner& rounds) {
  SweepPlan plan(config, rounds);
  make_strategy(config.strategy)->run(plan);
  return plan.take_outcome();
}

}  // namespace attain::time_sweep
