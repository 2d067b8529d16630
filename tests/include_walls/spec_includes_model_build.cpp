// Must not compile with attain_spec's include path: reading a spec compiles nothing (the
// registry's loader builds inline models: io/models, given by the CLI).
#include "io/models/model_builder.hpp"
#include "io/spec/sweep_spec.hpp"
