// The options every journaled command (sweep, identify, profile) shares, declared
// once so that their names, defaults and help texts cannot drift apart.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/cli/parse_util.hpp"

namespace attain::cli {

struct RunOptions {
  std::string output;
  int threads = kEveryCore;  // --threads not given: every core
  bool overwrite = false;
  bool resume = false;
  bool progress = false;
  bool no_trace = false;
  std::vector<std::string> models;  // libraries to load
};

// -o/--output, --threads, --overwrite, --resume, --progress, --no-trace and --models.
// output_help: what -o holds ("Results file (HDF5)"); tasks: what the run is made of,
// in the plural ("terminal problems", "starts", "profile points").
void add_run_options(CLI::App* command, RunOptions& options, const std::string& output_help, const std::string& tasks);

// --allow-large: past the memory guard (memory_guard.hpp). run: "a sweep".
void add_allow_large_option(CLI::App* command, bool& allow_large, const std::string& run);

// --ignore-checksum, for every command that reads a results file.
void add_ignore_checksum_option(CLI::App* command, bool& ignore_checksum);

// A run whose every task failed: its file is kept (it says why), but the run produced
// no result. The CLI prints "attain: " and what() and exits with code 1.
class EveryTaskFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace attain::cli
