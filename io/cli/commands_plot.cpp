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
#include "io/models/installation.hpp"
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

// The script: ATTAIN_PLOT_SCRIPT, else the one installed beside this program.
std::string plot_script() { return installation::plot_script().string(); }

struct PlotOptions {
  std::string file, dir, format = "png", prefix;
  bool prefix_given = false;
  int dpi = 0;  // 0: the script's default
  bool ignore_checksum = false;
};

int run_plot(const PlotOptions& o) {
  const std::string& file = o.file;
  const std::string& dir = o.dir;
  const bool ignore_checksum = o.ignore_checksum;
  if (std::filesystem::exists(file)) store::verify_results_file(file, ignore_checksum);  // h5py is HDF5 too
  const std::string py = python(), script = plot_script();
  if (!std::filesystem::exists(py))
    throw InputError("attain plot needs " + py +
                     " with python3-h5py and python3-matplotlib (run scripts/install-deps.sh)");
  if (!std::filesystem::exists(script)) throw InputError("the plot script '" + script + "' is missing");
  std::vector<std::string> args{py, script, file, "-o", dir, "--format", o.format};
  if (o.dpi > 0) args.insert(args.end(), {"--dpi", std::to_string(o.dpi)});
  if (o.prefix_given) args.insert(args.end(), {"--prefix", o.prefix});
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
  auto o = std::make_shared<PlotOptions>();
  auto* cmd =
      app.add_subcommand("plot",
                         "Draw the figures of a results file: phi(tau) with tau* (or tau0 and m0), the "
                         "optimal controls with their bounds and switching times, the states, the costates and "
                         "switching functions; an identification's starts, estimates and fits; profiles. Each "
                         "figure is FOLDER/<prefix>_<figure>.<format>, the prefix being the results file's name "
                         "(so that several files can share a folder); the files written are listed.");
  cmd->add_option("file", o->file, "Results file (HDF5) written by attain")->required();
  cmd->add_option("-o,--output", o->dir, "Folder for the figures (created if missing)")->required();
  cmd->add_option("--format", o->format, "File format of the figures: png (default), svg or pdf")
      ->check(CLI::IsMember({"png", "svg", "pdf"}));
  cmd->add_option("--dpi", o->dpi, "Resolution of a PNG in dots per inch (30 to 1200; default 110)")
      ->check(CLI::Range(30, 1200));
  cmd->add_option("--prefix", o->prefix,
                  "Start of every figure's file name (default: the results file's name without .h5)")
      ->each([o](const std::string&) { o->prefix_given = true; });
  add_ignore_checksum_option(cmd, o->ignore_checksum);
  cmd->footer(
      "Example:\n  attain plot robot.h5 -o figures/                # figures/robot_phi.png, ...\n"
      "  attain plot robot.h5 -o figures/ --format svg");
  cmd->callback([o] {
    const int rc = run_plot(*o);
    if (rc != 0)
      throw ExitCode{rc};  // the script has said why on stderr (braces: clang 14 has no parenthesised aggregate init)
  });
}

}  // namespace attain::cli
