// Must not compile with attain_engine's include path: engine/ includes nothing outside engine/.
#include "engine/errors.hpp"
#include "sweeps/identification/start_sampler.hpp"
