// The identification spec (TOML): what `attain identify` reads. See docs/specs.md.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/spec/toml_reader.hpp"
#include "models/registry.hpp"
#include "sweeps/identification/multistart.hpp"

namespace attain::spec {

// Where an experiment's data are: a file, or a synthesis from true parameters.
// Read with the spec; read or made after it (io/data: load_data).
struct DataSource {
  std::string file;     // the CSV or HDF5 file (relative to the spec's folder), or empty: synthesised
  std::string dataset;  // a 2-D dataset of an HDF5 file (t and the states), or empty: CSV
  // The synthesis (the times are the experiment's data.t already): the model's full
  // parameter vector (and the observables' q), σ per observable (empty: noise-free) and the
  // noise's seed.
  std::vector<double> true_parameters;
  std::vector<double> true_observation_parameters;  // the observables' q (none without [observables])
  std::vector<double> noise;
  std::uint64_t seed = 1;
  std::string words;  // "synthesized (seed …)" or the file read
  std::string write;  // a CSV to write the (synthesized) data to, or empty
};

// Read, the spec holds everything but the data's values (each experiment's data have
// the weights, form, noise model and, when synthesised, the times); io/data's load_data
// adds them and validates the whole problem.
//
// A spec holds one experiment ([problem] x0, [input], [data]) or a study of several
// ([[experiment]] tables, each with a name, x0, input, data and parameters of its own).
struct IdentifySpec {
  std::string path;
  std::string text;  // verbatim, stored in the results file
  std::string model;
  std::string model_library;  // the library the spec names by path, or empty
  MultiStartConfig config;
  std::vector<DataSource> data;         // per experiment
  std::string data_source;              // in words: the one experiment's source, or each experiment's
  std::vector<std::string> data_paths;  // the data files read (none when synthesised)
  // True when the spec names no integrator and the model's stiffness chose it
  // (Dormand–Prince for a non-stiff model, CVODES BDF otherwise).
  bool integrator_from_model = false;
  // The spec's file, so that what is checked after reading (the data) names its lines.
  std::shared_ptr<const SpecFile> file;
};

// The identification's integrator as a results file names it (the engine's name).
using attain::integrator_name;

IdentifySpec read_identify_spec(const std::string& path, const ModelRegistry& registry);
// The same from a spec's text (a results file's copy of it), read as if it were at `path`.
IdentifySpec read_identify_spec_text(const std::string& path, std::string text, const ModelRegistry& registry);

}  // namespace attain::spec
