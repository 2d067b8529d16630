// attain: time-optimal control and multi-start identification for ODE systems.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#ifdef __GLIBC__
#include <malloc.h>  // mallopt
#endif

#include "io/cli/entry.hpp"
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
  const attain::cli::Outcome outcome = attain::cli::run_command_line(argc, argv);
  if (outcome.skip_hdf5_teardown) exit_without_hdf5_teardown(outcome.code);
  return outcome.code;
}
