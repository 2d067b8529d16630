// Must not compile with attain_store's include path: the store never reads a spec
// (its writers take the configs and the spec's copy, SpecCopy).
#include "io/store/kinds/sweep.hpp"
#include "io/spec/sweep_spec.hpp"
