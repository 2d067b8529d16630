// The identification spec (TOML): what `attain identify` reads. See docs/specs.md.
#pragma once

#include <string>

#include "models/registry.hpp"
#include "sweeps/identification/multistart.hpp"

namespace attain::spec {

struct IdentifySpec {
  std::string path;
  std::string text;  // verbatim, stored in the results file
  std::string model;
  MultiStartConfig config;
  std::string data_source;  // "synthesized (seed …)" or the file read
  std::string data_path;    // the data file read, or empty (synthesised)
  std::string write_data;   // a CSV to write the (synthesized) data to, or empty
  // True when the spec names no integrator and the model's stiffness chose it
  // (Dormand–Prince for a non-stiff model, CVODES BDF otherwise).
  bool integrator_from_model = false;
};

// The identification's integrator as a results file names it (the engine's name).
using attain::integrator_name;

IdentifySpec read_identify_spec(const std::string& path, const ModelRegistry& registry);
// The same from a spec's text (a results file's copy of it), read as if it were at `path`.
IdentifySpec read_identify_spec_text(const std::string& path, std::string text, const ModelRegistry& registry);

// CSV with a header `t,<state names…>` (names must match the model's, in order).
Observations read_observations_csv(const std::string& path, const ModelInfo& info);
void write_observations_csv(const std::string& path, const Observations& o, const ModelInfo& info);

}  // namespace attain::spec
