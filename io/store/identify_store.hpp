// The HDF5 layout of a multi-start identification (docs/results.md).
#pragma once

#include <string>

#include "io/spec/identify_spec.hpp"
#include "io/store/sweep_store.hpp"

namespace attain::store {

void write_identify_file(const std::string& path, const spec::IdentifySpec& spec, const RunInfo& run,
                         const MultiStartOutcome& outcome);

}  // namespace attain::store
