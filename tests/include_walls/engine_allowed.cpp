// Must compile with attain_engine's include path: the control for the engine walls.
#include "engine/errors.hpp"
#include "engine/model/model.hpp"
