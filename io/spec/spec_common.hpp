// Pieces every spec has: the model, by name, and overrides of its parameters.
#pragma once

#include <vector>

#include "engine/optim/optimizer.hpp"
#include "engine/problems/observation.hpp"
#include "engine/problems/terminal_solve.hpp"
#include "io/spec/toml_reader.hpp"
#include "models/registry.hpp"

namespace attain::spec {

// What every spec begins with: `model` (by name; InputError with its line when
// unknown), an optional `description`, and [parameters] overriding the model's defaults.
struct SpecHeader {
  ModelPtr model;
  std::string model_library;       // the library `model = "lib.so"` names (full path), or empty
  std::vector<double> parameters;  // the model's full vector
};
SpecHeader read_spec_header(TableReader& root, const ModelRegistry& registry);

// The model a spec file names or defines (the rest of the spec is not read).
ModelPtr read_spec_model(const std::string& path, const ModelRegistry& registry);

// The [solver] table both spec kinds share: method and the optimiser's options
// (ranges are checked by OptimizerOptions::validate). Returns the keys it read,
// for reject_unknown_keys together with a spec kind's own.
std::vector<std::string> read_solver_table(TableReader& solver, OptimizerMethod& method, OptimizerOptions& options);

// NAME = VALUE overrides in `table`, written into p (the model's full vector) or, for a
// name of the observation function's own parameters (when h is given), into q.
void read_parameter_overrides(TableReader& table, const ModelInfo& info, std::vector<double>& p,
                              const ObservationFunction* h = nullptr, std::vector<double>* q = nullptr);

// InputError at the key's line when v does not have `expected` values ("x0: has 3
// values, but model 'm' states number 4").
void require_length(TableReader& t, const std::string& key, const std::vector<double>& v, int expected,
                    const std::string& what);

}  // namespace attain::spec
