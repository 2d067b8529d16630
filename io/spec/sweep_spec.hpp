// The sweep spec (TOML): what `attain sweep` reads. See docs/specs.md for the keys.
#pragma once

#include <string>

#include "io/spec/parameter_sweep_spec.hpp"
#include "models/registry.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::spec {

struct SweepSpec {
  std::string path;
  std::string text;  // verbatim, stored in the results file
  std::string model;
  std::string model_library;  // the library the spec names by path, or empty
  TimeSweepConfig config;
  // [parameter_sweep]: the sweep above at every point of this grid.
  std::optional<ParameterSweepSection> parameter_sweep;
};

// The parameter sweep of a spec that has [parameter_sweep] (its threads: the base's).
ParameterSweepConfig parameter_sweep_config(const SweepSpec& s, bool allow_large_grid = false);

// Parses and validates; InputError names the file, line, table and key at fault.
SweepSpec read_sweep_spec(const std::string& path, const ModelRegistry& registry);
// The same from a spec's text (a results file's copy of it), read as if it were at `path`.
SweepSpec read_sweep_spec_text(const std::string& path, std::string text, const ModelRegistry& registry);

}  // namespace attain::spec
