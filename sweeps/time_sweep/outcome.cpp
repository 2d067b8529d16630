// How a sweep ends: τ* and its bracket, or m0 and τ0, the polished task whose
// costate the sign check uses, and the outcome in words.
#include <algorithm>
#include <sstream>

#include "engine/validate.hpp"
#include "sweeps/time_sweep/sweep_plan.hpp"

namespace attain::time_sweep {

int SweepPlan::polish(int i) {
  if (i < 0 || results_[i].status.failed()) return i;
  if (results_[i].phi < kNearMiss * config_.phi_tolerance) return i;  // polished in its own task
  TauTask t = task(results_[i].tau, results_[i].intervals, {"warm"}, {warm_from(i)});
  t.polish_scale = std::max(results_[i].J, floor());
  const int p = run_one(std::move(t));
  if (results_[p].status.failed() || results_[p].J > results_[i].J) return i;
  return p;
}

void SweepPlan::finish_reached(int a, int b) {
  out_.reached = true;
  out_.tau_star = results_[b].tau;
  out_.bracket_lo = results_[a].tau;
  out_.bracket_hi = results_[b].tau;
  out_.optimal_task = b;
  out_.bracket_lo_task = polish(a);
  std::ostringstream msg;
  msg << "the target is reached: tau* = " << format_number(out_.tau_star) << " (phi ≤ "
      << format_number(config_.phi_tolerance) << " first in [" << format_number(out_.bracket_lo) << ", "
      << format_number(out_.bracket_hi) << "])";
  if (results_[out_.bracket_lo_task].reached)
    msg << "; polishing the lower end reached the target too, so tau* may be below " << format_number(out_.bracket_lo);
  out_.message = msg.str();
  locate_phi_min();
}

void SweepPlan::finish_reached_at_start(int b, std::string message) {
  out_.reached = true;
  out_.tau_star = results_[b].tau;
  out_.bracket_hi = out_.tau_star;
  out_.optimal_task = b;
  out_.message = std::move(message);
  locate_phi_min();
}

void SweepPlan::finish_not_reached(std::string message) {
  out_.message = std::move(message);
  out_.reached = false;
  locate_phi_min();
  if (out_.optimal_task >= 0) {
    out_.optimal_task = polish(out_.optimal_task);
    out_.phi_min = std::min(out_.phi_min, results_[out_.optimal_task].phi);
  }
  std::ostringstream msg;
  msg << out_.message << ": the nearest approach is m0 = " << format_number(out_.phi_min)
      << " at tau0 = " << format_number(out_.tau_at_phi_min);
  out_.message = msg.str();
}

void SweepPlan::locate_phi_min() {
  int best = -1;
  for (int i = 0; i < static_cast<int>(results_.size()); ++i) {
    const TauResult& r = results_[i];
    if (r.status.failed() || r.intervals != full_intervals()) continue;
    if (best < 0 || r.phi < results_[best].phi || (r.phi == results_[best].phi && r.tau < results_[best].tau)) best = i;
  }
  if (best < 0) {  // only coarse results
    for (int i = 0; i < static_cast<int>(results_.size()); ++i)
      if (!results_[i].status.failed() && (best < 0 || results_[i].phi < results_[best].phi)) best = i;
  }
  if (best < 0) {
    out_.message += " (every terminal problem failed)";
    return;
  }
  out_.phi_min = results_[best].phi;
  out_.tau_at_phi_min = results_[best].tau;
  if (!out_.reached) out_.optimal_task = best;
}

SweepOutcome SweepPlan::take_outcome() {
  out_.tasks = std::move(results_);
  results_.clear();
  points_.clear();
  return std::move(out_);
}

}  // namespace attain::time_sweep
