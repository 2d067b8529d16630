// A model written as equations in a spec's [model] table: read and turned into C++
// (models/inline); the registry's loader builds and loads it (the CLI's: through the
// model cache of io/models).
#pragma once

#include "io/spec/toml_reader.hpp"
#include "models/registry.hpp"

namespace attain::spec {

// The model of a [model] table. InputError at the key's line for a bad
// declaration or expression (with the token), a name that a registered model
// already has, or equations that do not compile (the compiler's first error, at
// the spec's line).
ModelPtr read_inline_model(TableReader& table, const ModelRegistry& registry);

}  // namespace attain::spec
