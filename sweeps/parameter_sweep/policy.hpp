// A grid point's policy: the optimal control at τ* (or at τ0, when the target is
// not reached), read as a switching structure — which bound each control sits on,
// arc by arc, and the times at which it switches. Two grid points with the same
// structure have policies that differ only in τ and the switching times, which is
// what makes recalling a policy between grid points by interpolation meaningful.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "sweeps/time_sweep.hpp"

namespace attain {

// One control's arcs: '+' on the upper bound, '-' on the lower bound, '0' an
// interior arc (a run of intervals off both bounds that is not a switch; see
// switching_structure).
struct ControlArcs {
  std::string arcs;              // e.g. "+-+"
  std::vector<double> switches;  // arcs.size() − 1 times: where each arc ends and the next begins
  double bang_fraction = 0.0;    // share of the intervals on a bound
};

// Near τ* the optimum of the discretised problem is not unique and smears a
// switch over a few intervals of intermediate values. A run off the bounds
// between two different bounds is read as the switch between them when it spans
// at most max(kMaxSwitchIntervals, N/20) intervals (as compute_optimal_trajectory
// reads every such run); between the same bound, or at either end of [0, τ], at
// most kMaxSwitchIntervals intervals is a blip. Longer runs are interior arcs: an
// interior arc shorter than 5% of τ is read as a switch.
inline constexpr int kMaxSwitchIntervals = 2;

// The arcs of u (N × m, interval-major) on [0, tau]; a value within 1% of the
// range of a bound counts as on it (as compute_optimal_trajectory counts it). A
// switch inside run i..j−1 sits where the time spent at the earlier bound ends.
std::vector<ControlArcs> switching_structure(const std::vector<double>& u, int intervals,
                                             const std::vector<double>& lower, const std::vector<double>& upper,
                                             double tau);

// "+-+ / +-" for two controls.
std::string structure_text(const std::vector<ControlArcs>& controls);

// The piecewise-constant control on `intervals` intervals of [0, tau] that the
// bang-bang arcs give: each interval holds the time average of the arcs over it
// (exact for the interval that holds a switch). Every arc must be a bang arc.
std::vector<double> bang_bang_control(const std::vector<ControlArcs>& controls, const std::vector<double>& lower,
                                      const std::vector<double>& upper, double tau, int intervals);

struct Policy {
  bool available = false;  // false: no control (every terminal problem of the point failed)
  bool reached = false;    // at τ*; otherwise the nearest approach at τ0
  double tau = std::numeric_limits<double>::quiet_NaN();
  double phi = std::numeric_limits<double>::quiet_NaN();  // of the kept control
  int intervals = 0;
  std::vector<double> u;  // intervals × m
  std::vector<double> final_state;
  std::vector<ControlArcs> controls;
  std::vector<double> sign_agreement;  // per control: eqs. 3.2–3.3, at the bracket's unreached end

  [[nodiscard]] bool bang_bang() const;  // every arc of every control on a bound
};

// The policy of a finished sweep of `config` (at its optimal task).
Policy make_policy(const TimeSweepConfig& config, const SweepOutcome& outcome);

}  // namespace attain
