// SIGINT and SIGTERM as a clean stop: the first one sets a flag that the running
// job's stop request reads before each task, so the tasks under way finish, the
// journal is flushed and closed, and the command exits 128 + the signal with
// --resume's instructions. A second one ends the process at once (the default
// action: the journal stays consistent, as after kill -9).
#pragma once

namespace attain::cli {

// Installed by run_journaled for the run of a journaled command.
void install_interrupt_handlers();
// The signal that asked for the stop, or 0.
int interrupt_signal() noexcept;
const char* signal_name(int signal) noexcept;
// For a host that runs several commands in one process (the Python module): forget an
// earlier stop before the next command; ask the running one to stop as `signal` does.
void clear_interrupt() noexcept;
void request_stop(int signal) noexcept;

}  // namespace attain::cli
