#include "io/cli/entry.hpp"

#include <H5Cpp.h>

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include "attain_version.hpp"
#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/run_options.hpp"
#include "io/mpi/mpi_run.hpp"
#include "io/store/h5.hpp"

namespace attain::cli {

Outcome run_command_line(int argc, char** argv) {
  CLI::App app{
      "attain — time-optimal control by terminal problems over a grid of final times\n"
      "(Sellami 1988), and multi-start parameter identification.",
      "attain"};
  app.set_version_flag("--version", std::string(ATTAIN_VERSION));
  app.require_subcommand(1);
  app.footer(
      "Example:\n  attain models\n  attain sweep specs/cylindrical_robot.toml -o robot.h5\n"
      "Run 'attain <command> --help' for a command's options.");
  add_models_command(app);
  add_simulate_command(app);
  add_sweep_command(app);
  add_identify_command(app);
  add_show_command(app);
  add_export_command(app);
  add_policy_command(app);
  add_profile_command(app);
  add_plot_command(app);
  add_model_tools_commands(app);
  add_petab_command(app);
  set_command_line(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help and version; a bad command line is bad input, exit code 2,
    // like every other (not CLI11's 104–114), said as every other error is.
    if (e.get_exit_code() == 0) return {app.exit(e)};
    std::string what = e.what();
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string commands;
      for (const CLI::App* c : app.get_subcommands({})) commands += (commands.empty() ? "" : ", ") + c->get_name();
      what = "'" + std::string(argv[1]) + "' is not a command (" + commands + ")";
    }
    std::cerr << "attain: error: " << what << "\nRun 'attain --help' (or 'attain COMMAND --help') for the options.\n";
    return {kExitInputError};
  } catch (const ExitCode& e) {
    // A stop that left batches out on other ranks: abort the job (MPI_Finalize would
    // wait for workers blocked sending rows nobody will receive).
    if (mpi::Session::work_left_behind()) mpi::Session::abort(e.code);
    return {e.code};
  } catch (const InputError& e) {
    std::cerr << "attain: error: " << e.what() << '\n';
    return {kExitInputError};
  } catch (const NumericalError& e) {
    std::cerr << "attain: error: " << e.what() << '\n';
    return {kExitNumericalError};
  } catch (const EveryTaskFailed& e) {  // its file is kept and says why
    std::cerr << "attain: " << e.what() << '\n';
    return {kExitNumericalError};
  } catch (const mpi::RankFailure& e) {  // a rank died or fell silent: the job cannot finish
    std::cerr << "attain: error: " << e.what() << "; continue with: " << resume_command_line(mpi::Session::size())
              << std::endl;
    mpi::Session::abort(kExitIoError);
  } catch (const IoError& e) {  // a file that cannot be written, moved or read back
    std::cerr << "attain: error: " << e.what() << '\n';
    return {kExitIoError, true};
  } catch (const std::logic_error& e) {  // InternalError (ATTAIN_ASSERT) and the library's own logic errors
    std::cerr << "attain: internal error: " << e.what()
              << "\n  (this is a bug in attain, not in your input: please report it with the command and spec)\n";
    return {kExitInternalError, true};
  } catch (const std::exception& e) {  // I/O: a journal that cannot be written, …
    std::cerr << "attain: error: " << e.what() << '\n';
    return {kExitIoError, true};
  } catch (const H5::Exception& e) {  // not a std::exception: a full disk, a vanished file
    const std::string cause = h5::system_cause();
    std::cerr << "attain: error: HDF5: " << e.getFuncName() << ": " << e.getDetailMsg()
              << (cause.empty() ? "" : ": " + cause) << '\n';
    return {kExitIoError, true};
  }
  return {0};
}

}  // namespace attain::cli
