#include "sweeps/time_sweep/sweep_plan.hpp"

#include <sstream>

#include "engine/validate.hpp"

namespace attain::time_sweep {

namespace {

campaign::Campaign<TauResult>::Options campaign_options(const TimeSweepConfig& c, const TaskSink& sink,
                                                        const ResumeCache* resume, const StopRequest& stop,
                                                        campaign::RemoteSolver<TauResult>* remote) {
  return {c.threads, sink, resume, stop, remote};
}

}  // namespace

SweepPlan::SweepPlan(const TimeSweepConfig& config, const TaskSink& sink, const ResumeCache* resume,
                     const StopRequest& stop, campaign::RemoteSolver<TauResult>* remote)
    : config_(config), solver_(config), campaign_(campaign_options(config, sink, resume, stop, remote)) {
  coarse_n_ = config.coarse_intervals > 0 ? config.coarse_intervals : solver_.full_intervals();
}

TauTask SweepPlan::task(double tau, int intervals, const std::vector<std::string>& starts,
                        std::vector<WarmStart> warm) {
  return make_tau_task(next_id_++, campaign_.rounds(), tau, intervals, starts, std::move(warm));
}

WarmStart SweepPlan::warm_from(int i) const {
  const TauResult& r = results_[i];
  std::ostringstream name;
  name << "warm:tau=" << format_number(r.tau);
  return WarmStart{name.str(), r.u, r.intervals};
}

std::vector<int> SweepPlan::run_round(const std::vector<TauTask>& tasks) {
  std::vector<TauResult> done = campaign_.run_round(solver_, tasks);
  std::vector<int> idx;
  for (TauResult& r : done) {
    idx.push_back(static_cast<int>(results_.size()));
    points_.push_back({r.tau, r.phi, r.reached, r.status.failed()});
    results_.push_back(std::move(r));
  }
  return idx;
}

}  // namespace attain::time_sweep
