// Must compile with attain_store's include path: the control for the store's walls.
#include "engine/errors.hpp"
#include "io/store/kinds/identify.hpp"
#include "io/store/kinds/parameter_sweep.hpp"
#include "io/store/kinds/profile.hpp"
#include "sweeps/time_sweep.hpp"
