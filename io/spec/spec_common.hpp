// Pieces every spec has: the model, by name, and overrides of its parameters.
#pragma once

#include <vector>

#include "io/spec/toml_reader.hpp"
#include "models/registry.hpp"

namespace attain::spec {

// The model named by the root key `model`; InputError with its line otherwise.
ModelPtr read_model(TableReader& root, const ModelRegistry& registry);

// NAME = VALUE overrides in `table`, written into p (the model's full vector).
void read_parameter_overrides(TableReader& table, const ModelInfo& info, std::vector<double>& p);

// InputError at the key's line when v does not have `expected` values ("x0: has 3
// values, but model 'm' states number 4").
void require_length(TableReader& t, const std::string& key, const std::vector<double>& v, int expected,
                    const std::string& what);

}  // namespace attain::spec
