// Sweeps and identifications across MPI ranks (built with -DATTAIN_MPI=ON;
// docs/cluster.md). Rank 0 runs the command as a single process would — the spec,
// the plan, the journal, the results file — and its round executor hands whole
// tasks to the other ranks (campaign::RemoteSolver), a batch of as many tasks as
// the rank has threads at a time, the next batch to whichever rank answers first
// (tasks differ in cost by 10–50×: a fixed split would leave ranks idle). The
// other ranks read the same spec and serve: solve the batch on their threads,
// send the rows back (packed by the row schema). The results are pure functions
// of their tasks, so the file is the single-process file.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace attain::mpi {

// A rank that failed or fell silent: the run cannot go on (the CLI aborts the job).
class RankFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// MPI for this process, when it was started by mpirun/srun: initialised at
// construction, finalised at destruction (after telling the workers to stop).
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  [[nodiscard]] static bool active();  // more than one rank
  [[nodiscard]] static int rank();
  [[nodiscard]] static int size();
  // Rank 0: ask every worker to stop serving (idempotent). Workers: no-op.
  static void release_workers();
  // Leaves the job at once with this code (a rank that failed or fell silent).
  [[noreturn]] static void abort(int code);
  // Rank 0 left batches unanswered on other ranks (a stop): their rows may still come,
  // and a worker blocked sending them never takes its stop, so the job must end by
  // abort(), not by MPI_Finalize.
  static void left_work_behind();
  [[nodiscard]] static bool work_left_behind();
};

// What rank 0 records of a run across ranks, for the results file.
struct RunLayout {
  int ranks = 1;
  std::vector<int> threads;        // per rank
  std::vector<std::string> hosts;  // per rank
  std::vector<long> pids;          // per rank (0 where not reported)
  std::vector<int> task_rank;      // per task id: the rank that solved it (-1: resumed)
};

// A worker's life: say hello (threads, host, pid), then solve each batch of packed
// tasks it is sent with solve_batch (which returns the packed rows) until told to
// stop. A worker outlives SIGTERM and SIGINT (mpirun's way of stopping every rank
// when one has died): rank 0 stops the run, tells it which ranks on its host are
// gone (a worker that died with the rest could not be told from the one that died
// first), then releases it; mpirun's SIGKILL a second later ends it otherwise.
void serve(int threads, const std::function<std::string(const std::vector<std::string>&)>& solve_batch);

}  // namespace attain::mpi
