// Starting controls for a terminal problem. The problem is not convex, so each
// τ is solved from several and the best is kept (ties: the first in the list).
// Every start is a function of the problem and of results already final, never
// of which thread runs what, so a sweep's numbers do not depend on the thread count.
#pragma once

#include <string>
#include <vector>

#include "engine/problems/terminal_problem.hpp"

namespace attain {

// "zero": 0 clipped into the bounds (the thesis's INTCON);
// "upper", "lower": every control on that bound;
// "bang_up_down", "bang_down_up": every control on one bound for the first half
//   of [0, τ] and on the other for the second (the rest-to-rest pattern);
// "warm": the solution at a neighbouring τ, its interval values kept (so rescaled
//   to the new τ), resampled to this problem's N.
inline const std::vector<std::string>& known_start_kinds() {
  static const std::vector<std::string> kinds{"zero", "upper", "lower", "bang_up_down", "bang_down_up", "warm"};
  return kinds;
}

// Throws InputError for an unknown kind, naming it.
void validate_start_kinds(const std::vector<std::string>& kinds, const std::string& field);

std::vector<double> starting_control(const TerminalProblem& problem, const std::string& kind);

// A piecewise-constant control on `from_intervals` intervals, resampled to the
// problem's N (exact when N is a multiple; otherwise the value at each interval's midpoint).
std::vector<double> resample_control(const std::vector<double>& u, int from_intervals, int to_intervals, int m);

}  // namespace attain
