// Must not compile with attain_store's include path: the store never reads a spec
// (its writers take the configs and the spec's copy, SpecCopy).
#include "io/store/sweep_store.hpp"
#include "io/spec/sweep_spec.hpp"
