// Must compile with attain_petab's include path: the control for PEtab's walls.
#include "engine/errors.hpp"
#include "io/petab/petab_simulate.hpp"
#include "models/inline/observables.hpp"
