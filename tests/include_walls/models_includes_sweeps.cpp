// Must not compile with attain_models' include path: models/ includes only engine/ and models/.
#include "models/double_integrator.hpp"
#include "sweeps/identification/start_sampler.hpp"
