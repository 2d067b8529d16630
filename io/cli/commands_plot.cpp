// `attain plot`: figures of a results file, drawn by io/plot/attain_plot.py with
// Debian's python3-matplotlib and python3-h5py (installed by scripts/install-deps.sh).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/run_options.hpp"
#include "io/store/seal.hpp"

extern char** environ;

namespace attain::cli {

namespace {

// The interpreter with Debian's h5py and matplotlib: /usr/bin/python3, not
// whatever python3 comes first on PATH. ATTAIN_PYTHON overrides it.
std::string python() {
  const char* env = std::getenv("ATTAIN_PYTHON");
  return env != nullptr && *env != '\0' ? env : "/usr/bin/python3";
}

// The script: ATTAIN_PLOT_SCRIPT, else the source tree this binary was built from.
std::string plot_script() {
  const char* env = std::getenv("ATTAIN_PLOT_SCRIPT");
  return env != nullptr && *env != '\0' ? env : ATTAIN_PLOT_SCRIPT_PATH;
}

int run_plot(const std::string& file, const std::string& dir, bool ignore_checksum) {
  if (std::filesystem::exists(file)) store::verify_results_file(file, ignore_checksum);  // h5py is HDF5 too
  const std::string py = python(), script = plot_script();
  if (!std::filesystem::exists(py))
    throw InputError("attain plot needs " + py +
                     " with python3-h5py and python3-matplotlib (run scripts/install-deps.sh)");
  if (!std::filesystem::exists(script)) throw InputError("the plot script '" + script + "' is missing");
  std::vector<std::string> args{py, script, file, "-o", dir};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, py.c_str(), nullptr, nullptr, argv.data(), environ) != 0) throw IoError("cannot start " + py);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : kExitIoError;
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  auto ignore_checksum = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("plot",
                                 "Draw the figures of a results file as PNGs: phi(tau) with tau* (or tau0 and m0), the "
                                 "optimal controls with their bounds and switching times, the states, the costates and "
                                 "switching functions.");
  cmd->add_option("file", *file, "Results file (HDF5) written by attain")->required();
  cmd->add_option("-o,--output", *dir, "Folder for the PNG files (created if missing)")->required();
  add_ignore_checksum_option(cmd, *ignore_checksum);
  cmd->footer("Example:\n  attain plot robot.h5 -o figures/");
  cmd->callback([file, dir, ignore_checksum] {
    const int rc = run_plot(*file, *dir, *ignore_checksum);
    if (rc != 0)
      throw ExitCode{rc};  // the script has said why on stderr (braces: clang 14 has no parenthesised aggregate init)
  });
}

}  // namespace attain::cli
