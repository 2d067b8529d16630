// Must not compile with attain_spec's include path: the spec reader never includes the CLI.
#include "io/spec/sweep_spec.hpp"
#include "io/cli/parse_util.hpp"
