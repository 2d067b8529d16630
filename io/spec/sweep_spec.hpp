// The sweep spec (TOML): what `attain sweep` reads. See docs/specs.md for the keys.
#pragma once

#include <string>

#include "models/registry.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain::spec {

struct SweepSpec {
  std::string path;
  std::string text;  // verbatim, stored in the results file
  std::string model;
  TimeSweepConfig config;
};

// Parses and validates; InputError names the file, line, table and key at fault.
SweepSpec read_sweep_spec(const std::string& path, const ModelRegistry& registry);

}  // namespace attain::spec
