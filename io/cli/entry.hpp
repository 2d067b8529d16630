// One command line, run in this process: what `attain`'s main() and the Python module
// (python/core.cpp) both call, so both give the same numbers and the same errors.
#pragma once

namespace attain::cli {

struct Outcome {
  int code = 0;  // the exit code (commands.hpp), 128 + the signal for a stopped run
  // HDF5's own teardown at exit may crash after this failure (a full disk): a program
  // leaves without it (main.cpp).
  bool skip_hdf5_teardown = false;
};

// Parses argv (argv[0] is the program's name) and runs the command; every error is
// said on stderr and becomes the outcome's code, none is thrown. Not reentrant: one
// command at a time in a process.
Outcome run_command_line(int argc, char** argv);

}  // namespace attain::cli
