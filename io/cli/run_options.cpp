#include "io/cli/run_options.hpp"

#include "io/cli/model_libraries.hpp"

namespace attain::cli {

void add_run_options(CLI::App* command, RunOptions& o, const std::string& output_help, const std::string& tasks) {
  command->add_option("-o,--output", o.output, output_help)->required();
  command->add_option("--threads", o.threads, "Worker threads (default: every core); results do not depend on it");
  command->add_flag("--overwrite", o.overwrite,
                    "Replace an existing results file, or the interrupted run in OUTPUT.partial");
  command->add_flag("--resume", o.resume,
                    "Continue an interrupted run from OUTPUT.partial: only the missing " + tasks + " are solved");
  command->add_flag("--progress", o.progress, "Draw the live progress line even when stderr is not a terminal");
  command->add_flag("--no-trace", o.no_trace, "Keep no per-iteration trace of the " + tasks + " (kept by default)");
  add_models_option(command, o.models);
}

void add_allow_large_option(CLI::App* command, bool& allow_large, const std::string& run) {
  command->add_flag("--allow-large", allow_large,
                    "Run " + run + " whose estimated memory is over half of this machine's (refused otherwise)");
}

void add_ignore_checksum_option(CLI::App* command, bool& ignore_checksum) {
  command->add_flag("--ignore-checksum", ignore_checksum,
                    "Read a results file whose checksum does not match (one you changed yourself); a damaged "
                    "file may then crash HDF5");
}

}  // namespace attain::cli
