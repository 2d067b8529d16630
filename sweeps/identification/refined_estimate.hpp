// The best estimate re-solved at a tight integrator tolerance, so that what is
// reported is limited by the data and not by the fit's integrator: at the default
// rtol 1e-8 a noise-free fit's estimates are off by up to 1e-5 relative (the
// integration error the optimiser fits), at 1e-12 by what the data allow. One local
// solve from the multistart's best estimate, on the calling thread, after the starts:
// it adds a line to the report and a group to the file, and changes nothing else
// (the starts, optima and identifiability are the multistart's).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "sweeps/campaign/task_status.hpp"
#include "sweeps/identification/multistart.hpp"

namespace attain {

struct RefinedEstimate {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // Whether it was re-solved: not when there is no best start, when the option is off
  // (refine_rtol = 0) or when the fit's own tolerance is already as tight.
  bool solved = false;
  std::string skipped;              // why not, in words (when !solved)
  double rtol = kNaN, atol = kNaN;  // the tolerances it was solved at
  std::vector<double> alpha;        // the estimate (the parameters' own units)
  double cost = kNaN;               // J there, at the tight tolerance
  double cost_before = kNaN;        // the multistart's best estimate's J, at the tight tolerance too
  int iterations = 0;
  TaskStatus status;
  // max_j |alpha_j - best_j| / max(|best_j|, tiny): how far it moved the estimate.
  double largest_relative_change = kNaN;
};

// From outcome.best_start, with the config's method and options (cost floor 0: the
// tight integration lets the cost fall further), at config.refine_rtol and the atol
// scaled by the same factor.
RefinedEstimate refine_best_estimate(const MultiStartConfig& config, const MultiStartOutcome& outcome);

}  // namespace attain
