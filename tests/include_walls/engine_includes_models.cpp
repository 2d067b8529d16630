// Must not compile with attain_engine's include path: the models sit above the engine.
#include "engine/errors.hpp"
#include "models/double_integrator.hpp"
