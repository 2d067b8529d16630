// [parameter_sweep] of a sweep spec: what is swept, over which values (docs/specs.md).
#pragma once

#include <optional>

#include "io/spec/toml_reader.hpp"
#include "models/registry.hpp"
#include "sweeps/parameter_sweep/parameter_grid.hpp"

namespace attain::spec {

struct ParameterSweepSection {
  ParameterGrid grid;  // axes in file order
  int concurrent_points = 32;
};

// nullopt when the spec has no [parameter_sweep]. Each key is a model parameter,
// or a state under [parameter_sweep.x0] / [parameter_sweep.target]; its value a
// list of numbers or a range { from, to, points, spacing = "linear" | "log" }.
// InputError at the key's line for a name the model lacks, an empty, reversed or
// oversized range, or a log range that reaches zero or changes sign.
std::optional<ParameterSweepSection> read_parameter_sweep(TableReader& root, const ModelInfo& info);

}  // namespace attain::spec
