// The HDF5 layout of a multi-start identification (docs/results.md).
#pragma once

#include <string>

#include "io/spec/identify_spec.hpp"
#include "io/store/sweep_store.hpp"

namespace attain::store {

// Writes what was computed, nothing more: the starts, the optima and the
// identifiability in the outcome, the fitted trajectory, and the starts on the
// search scale for pyPESTO's layout.
void write_identify_file(const std::string& path, const spec::IdentifySpec& spec, const RunInfo& run,
                         const MultiStartOutcome& outcome, const IdentificationFit& fit,
                         const SearchScaleView& search_scale);

}  // namespace attain::store
