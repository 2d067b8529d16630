// Must compile with attain_store's include path: the control for the store's walls.
#include "engine/errors.hpp"
#include "io/store/identify_store.hpp"
#include "io/store/parameter_sweep_store.hpp"
#include "io/store/profile_store.hpp"
#include "sweeps/time_sweep.hpp"
