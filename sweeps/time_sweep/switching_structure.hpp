// The switching structure a piecewise-constant control shows: which bound each
// control sits on, arc by arc, and where it switches (inside an interval, from
// the interval's mean value). Read by the polish of τ* (its starting structure)
// and by the parameter sweep's policies (recall between grid points of one structure).
#pragma once

#include <string>
#include <vector>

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

}  // namespace attain
