// Must not compile with attain_petab's include path: PEtab's reading and simulation stand on
// the engine and the models alone, not on the sweeps.
#include "io/petab/petab_simulate.hpp"
#include "sweeps/time_sweep.hpp"
