// What `attain sweep` shares between a single sweep and a parameter sweep (a spec
// with [parameter_sweep]): its options and the estimate of its task count.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "io/cli/memory_guard.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/run_options.hpp"
#include "io/spec/sweep_spec.hpp"

namespace attain::cli {

struct SweepOptions {
  std::string spec;
  RunOptions run;  // -o, --threads, --overwrite, --resume, --progress, --no-trace, --models
  std::string strategy;
  std::string method;
  bool allow_large_grid = false;
  bool allow_large = false;  // past the memory guard (memory_guard.hpp)
  bool no_polish = false;    // keep the grid's τ*: no switching-time polish
};

// Tasks a sweep will likely run: the grid, the bracket check and the k-section rounds.
int expected_sweep_tasks(const TimeSweepConfig& c);
// The memory a single sweep will need (what the guard checks before it starts).
MemoryEstimate sweep_memory(const TimeSweepConfig& c);

// The parameter sweep of `s` (read, its threads and overrides applied), from the
// journal to the results file and the summary; t0: when the command started.
void run_parameter_sweep_command(const SweepOptions& opt, const spec::SweepSpec& s,
                                 std::chrono::steady_clock::time_point t0);

}  // namespace attain::cli
