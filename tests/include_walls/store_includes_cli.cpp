// Must not compile with attain_store's include path: the store never includes the CLI.
#include "io/store/journal.hpp"
#include "io/cli/progress.hpp"
