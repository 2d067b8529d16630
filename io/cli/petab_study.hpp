// A PEtab problem read as the identification spec `attain identify` and `attain profile`
// run: its problem (io/petab/petab_identify.hpp), the model compiled through the cache, the
// problem's files as the spec's text (petab_text), which a resumed run and a profile compare.
#pragma once

#include <string>

#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"

namespace attain::cli {

// Whether `path` names a PEtab problem (its YAML file) rather than a spec.
bool is_petab_problem(const std::string& path);

// starts 0: 100. InputError naming the table, row and column of what is not supported.
spec::IdentifySpec petab_identify_spec(const std::string& path, const ModelRegistry& registry, int starts, int seed);

}  // namespace attain::cli
