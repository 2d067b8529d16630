// Must not compile with attain_petab's include path: reading and simulating a PEtab problem
// writes no results file (the CLI writes what it makes).
#include "io/petab/petab_problem.hpp"
#include "io/store/h5.hpp"
