// The transport of a build without MPI (`attain`; `attain-mpi` links mpi_run.cpp
// instead, from the same objects otherwise): one process, no other rank. Every
// command then runs its RankedRun inert, with no #ifdef of its own.
#include <cstdlib>
#include <iostream>

#include "engine/errors.hpp"
#include "io/mpi/mpi_coordinator.hpp"
#include "io/mpi/mpi_run.hpp"

namespace attain::mpi {

namespace {

// Ranks the launcher started, from the variables OpenMPI, MPICH and PMIx set.
int launched_ranks() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
    if (const char* s = std::getenv(v); s != nullptr) return std::atoi(s);
  return 1;
}

[[noreturn]] void no_ranks() {
  detail::assertion_failed("false", __FILE__, __LINE__, "a single process has no ranks to talk to");
}

}  // namespace

Session::Session(int& /*argc*/, char**& /*argv*/) {
  // Under mpirun, every rank of this binary would run the whole command and write the
  // same output: say which binary spreads the work instead.
  if (const int ranks = launched_ranks(); ranks > 1) {
    std::cerr << "attain: error: started as one of " << ranks
              << " MPI ranks, but this attain is built without MPI: run attain-mpi under mpirun "
                 "(docs/cluster.md)\n";
    std::_Exit(2);
  }
}
Session::~Session() = default;
bool Session::active() { return false; }
int Session::rank() { return 0; }
int Session::size() { return 1; }
void Session::release_workers() {}
void Session::abort(int code) { std::_Exit(code); }
void Session::left_work_behind() {}
bool Session::work_left_behind() { return false; }

void serve(int /*threads*/, const std::function<std::string(const std::vector<std::string>&)>& /*solve_batch*/) {
  no_ranks();
}

Transport::Transport() { no_ranks(); }
void Transport::send_batch(int /*rank*/, const std::vector<std::string>& /*packed_tasks*/) { no_ranks(); }
std::pair<int, std::string> Transport::receive(const std::vector<int>& /*busy_ranks*/) { no_ranks(); }
std::optional<std::pair<int, std::string>> Transport::try_receive(const std::vector<int>& /*busy_ranks*/,
                                                                  double /*wait_seconds*/) {
  no_ranks();
}
std::string Transport::ranks_gone() const { no_ranks(); }

}  // namespace attain::mpi
