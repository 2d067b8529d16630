// Must not compile with attain_spec's include path: reading a spec writes no file.
#include "io/spec/identify_spec.hpp"
#include "io/store/h5.hpp"
