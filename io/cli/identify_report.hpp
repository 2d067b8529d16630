// Lines of an identification's report that `identify` prints and `show` prints again
// from the file: one source for both.
#pragma once

#include <string>
#include <vector>

#include "io/store/kinds/identify.hpp"

namespace attain::cli {

// "refined at rtol 1e-12: J 2e-23 (4e-15 before); the estimates moved by 3e-06 relative
// at most: a = 0.5, ..." or "not refined (skipped: ...)".
std::string refined_estimate_line(const store::RefinedAttributes& refined, const std::vector<double>& estimates,
                                  const std::vector<std::string>& names);

// A study's experiment alone: "experiment 'radial' alone: rank 1 of its 5 parameters" and
// its summary's lines, indented; then, once after the last, what only the design determines.
std::string experiment_identifiability_lines(const std::string& name, int rank, int parameters,
                                             const std::string& summary);
std::string design_identifiability_line(int design_rank, const std::vector<int>& experiment_ranks);

// "  observables: larvae = B / S; greenness = scale * E + offset\n", or "" when the data
// observe the states.
std::string observables_line(const std::vector<std::string>& names, const std::vector<std::string>& formulas);

}  // namespace attain::cli
