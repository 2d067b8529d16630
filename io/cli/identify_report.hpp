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

// A study's experiments alone, each "experiment 'radial' alone: rank 1 of its 5 parameters"
// and its summary's lines, indented; then what only the design (of rank design_rank over the
// same unknowns) determines. "" for a one-experiment file (no experiments).
std::string experiments_identifiability_report(
    const std::vector<store::IdentifyFile::ExperimentIdentifiability>& experiments, int design_rank);

// "  observables: larvae = B / S; greenness = scale * E + offset\n", or "" when the data
// observe the states.
std::string observables_line(const std::vector<std::string>& names, const std::vector<std::string>& formulas);

}  // namespace attain::cli
