// Must not compile with attain_spec's include path: reading a spec reads no data file and
// synthesises nothing (io/data loads the data after reading).
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
