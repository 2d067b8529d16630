// Each CLI command adds itself to the app; main() only dispatches and turns
// errors into exit codes.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace attain::cli {

void add_models_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_show_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_policy_command(CLI::App& app);
void add_profile_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_identify_command(CLI::App& app);
void add_model_tools_commands(CLI::App& app);  // build-model, check-model
void add_petab_command(CLI::App& app);         // petab check, petab simulate

// Thrown by a command that has already reported its error, to exit with `code`.
struct ExitCode {
  int code;
};

// The command line as typed, for the provenance stored in results files.
void set_command_line(int argc, char** argv);
const std::string& command_line();
// The command that continues this run from its journal: the same arguments without
// --overwrite, with --resume, after `mpirun -np RANKS` when ranks > 1.
std::string resume_command_line(int ranks);

// Exit codes: 0 success, 1 a computation that could not produce its result,
// 2 bad input (spec, arguments, data), 3 an I/O or other failure, 4 an internal
// error (a broken invariant of attain itself: a bug to report).
inline constexpr int kExitNumericalError = 1;
inline constexpr int kExitInputError = 2;
inline constexpr int kExitIoError = 3;
inline constexpr int kExitInternalError = 4;

}  // namespace attain::cli
