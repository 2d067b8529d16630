// Must not compile with attain_sweeps' include path: sweeps/ never includes io/.
#include "sweeps/identification/start_sampler.hpp"
#include "io/cli/progress.hpp"
