// Must compile with attain_sweeps' include path: the control for the sweeps wall.
#include "engine/errors.hpp"
#include "models/double_integrator.hpp"
#include "sweeps/identification/start_sampler.hpp"
