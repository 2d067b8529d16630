// Must compile with attain_models' include path: the control for the models wall.
#include "engine/errors.hpp"
#include "models/double_integrator.hpp"
