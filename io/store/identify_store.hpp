// The HDF5 layout of a multi-start identification (docs/results.md).
#pragma once

#include <string>

#include "io/spec/identify_spec.hpp"
#include "io/store/sweep_store.hpp"

namespace attain::store {

// A start's exitflag in pyPESTO's layout, in the convention of pyPESTO's default
// optimiser (scipy's L-BFGS-B status): 0 converged, 1 an iteration or evaluation
// limit, 2 stopped otherwise (a line search that found no lower J), −1 failed (as
// pyPESTO marks a start whose objective raised). The stop reason itself is in
// the message and in /identify/stop_reason.
int pypesto_exitflag(const TaskStatus& status);

// Writes what was computed, nothing more: the starts, the optima and the
// identifiability in the outcome, the fitted trajectory, and the starts on the
// search scale for pyPESTO's layout.
// pypesto_history: also every start's trace as pyPESTO's /history (large: a group per iterate).
void write_identify_file(const std::string& path, const spec::IdentifySpec& spec, const RunInfo& run,
                         const MultiStartOutcome& outcome, const IdentificationFit& fit,
                         const SearchScaleView& search_scale,
                         bool pypesto_history = false);

}  // namespace attain::store
