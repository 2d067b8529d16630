// Must compile with attain_spec's include path: the control for the spec's walls.
#include "engine/errors.hpp"
#include "io/spec/identify_spec.hpp"
#include "io/spec/sweep_spec.hpp"
#include "sweeps/time_sweep.hpp"
