// attain: time-optimal control and multi-start identification for ODE systems.
#include <H5Cpp.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#ifdef __GLIBC__
#include <malloc.h>  // mallopt
#endif

#include "attain_version.hpp"
#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/run_options.hpp"
#include "io/store/h5.hpp"
#include "io/mpi/mpi_run.hpp"

namespace {

// glibc's allocator hands memory back to the system as soon as a block of over
// 128 KiB is freed, and maps every larger block afresh: each task's workspaces and
// the results file's column buffers then page-fault anew, page by page. On a
// virtual machine a page fault costs about 10 microseconds (measured here: 3 400
// faults, a quarter of a robot sweep's 0.14 s). Keep freed memory for reuse: large
// blocks come from the heap (up to glibc's own dynamic limit, 32 MiB) and the heap
// shrinks only past 256 MiB of free memory at its top. The peak is unchanged.
void keep_freed_memory_for_reuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

// After a failed close (a full disk) HDF5's own teardown at exit can crash (seen:
// H5close → H5G_close segfaults), which would hide the exit code. Every file of
// ours is closed or abandoned when this runs: leave without that teardown.
[[noreturn]] void exit_without_hdf5_teardown(int code) {
  attain::mpi::Session::release_workers();  // they wait for work that will not come
  std::cout.flush();
  std::cerr.flush();
  std::_Exit(code);
}

}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory_for_reuse();
  // attain-mpi under mpirun/srun: MPI for the life of the process (docs/cluster.md);
  // otherwise nothing.
  const attain::mpi::Session mpi_session(argc, argv);
  CLI::App app{
      "attain — time-optimal control by terminal problems over a grid of final times\n"
      "(Sellami 1988), and multi-start parameter identification.",
      "attain"};
  app.set_version_flag("--version", std::string(ATTAIN_VERSION));
  app.require_subcommand(1);
  app.footer(
      "Example:\n  attain models\n  attain sweep specs/cylindrical_robot.toml -o robot.h5\n"
      "Run 'attain <command> --help' for a command's options.");
  attain::cli::add_models_command(app);
  attain::cli::add_simulate_command(app);
  attain::cli::add_sweep_command(app);
  attain::cli::add_identify_command(app);
  attain::cli::add_show_command(app);
  attain::cli::add_export_command(app);
  attain::cli::add_policy_command(app);
  attain::cli::add_profile_command(app);
  attain::cli::add_plot_command(app);
  attain::cli::add_model_tools_commands(app);
  attain::cli::set_command_line(argc, argv);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints help and version; a bad command line is bad input, exit code 2,
    // like every other (not CLI11's 104–114), said as every other error is.
    if (e.get_exit_code() == 0) return app.exit(e);
    std::string what = e.what();
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string commands;
      for (const CLI::App* c : app.get_subcommands({})) commands += (commands.empty() ? "" : ", ") + c->get_name();
      what = "'" + std::string(argv[1]) + "' is not a command (" + commands + ")";
    }
    std::cerr << "attain: error: " << what << "\nRun 'attain --help' (or 'attain COMMAND --help') for the options.\n";
    return attain::cli::kExitInputError;
  } catch (const attain::cli::ExitCode& e) {
    // A stop that left batches out on other ranks: abort the job (MPI_Finalize would
    // wait for workers blocked sending rows nobody will receive).
    if (attain::mpi::Session::work_left_behind()) attain::mpi::Session::abort(e.code);
    return e.code;
  } catch (const attain::InputError& e) {
    std::cerr << "attain: error: " << e.what() << '\n';
    return attain::cli::kExitInputError;
  } catch (const attain::NumericalError& e) {
    std::cerr << "attain: error: " << e.what() << '\n';
    return attain::cli::kExitNumericalError;
  } catch (const attain::cli::EveryTaskFailed& e) {  // its file is kept and says why
    std::cerr << "attain: " << e.what() << '\n';
    return attain::cli::kExitNumericalError;
  } catch (const attain::mpi::RankFailure& e) {  // a rank died or fell silent: the job cannot finish
    std::cerr << "attain: error: " << e.what()
              << "; continue with: " << attain::cli::resume_command_line(attain::mpi::Session::size()) << std::endl;
    attain::mpi::Session::abort(attain::cli::kExitIoError);
  } catch (const attain::IoError& e) {  // a file that cannot be written, moved or read back
    std::cerr << "attain: error: " << e.what() << '\n';
    exit_without_hdf5_teardown(attain::cli::kExitIoError);
  } catch (const std::logic_error& e) {  // InternalError (ATTAIN_ASSERT) and the library's own logic errors
    std::cerr << "attain: internal error: " << e.what()
              << "\n  (this is a bug in attain, not in your input: please report it with the command and spec)\n";
    exit_without_hdf5_teardown(attain::cli::kExitInternalError);
  } catch (const std::exception& e) {  // I/O: a journal that cannot be written, …
    std::cerr << "attain: error: " << e.what() << '\n';
    exit_without_hdf5_teardown(attain::cli::kExitIoError);
  } catch (const H5::Exception& e) {  // not a std::exception: a full disk, a vanished file
    const std::string cause = attain::h5::system_cause();
    std::cerr << "attain: error: HDF5: " << e.getFuncName() << ": " << e.getDetailMsg()
              << (cause.empty() ? "" : ": " + cause) << '\n';
    exit_without_hdf5_teardown(attain::cli::kExitIoError);
  }
  return 0;
}
