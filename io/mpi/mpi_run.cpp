#include "io/mpi/mpi_run.hpp"

#include <mpi.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "io/mpi/mpi_coordinator.hpp"
#include "sweeps/campaign/bytes.hpp"

namespace attain::mpi {

namespace {

enum Tag { kHello = 1, kBatch = 2, kRows = 3, kStop = 4 };

bool g_active = false;
int g_rank = 0, g_size = 1;
bool g_released = false;
bool g_work_left_behind = false;

// Started by a launcher (mpirun, srun) that set up a world of ranks?
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "SLURM_STEP_ID"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

// This boot of this machine: two nodes (containers) may share a host name, and a pid
// means something only on its own machine.
std::string boot_id() {
  std::ifstream in("/proc/sys/kernel/random/boot_id");
  std::string id;
  std::getline(in, id);
  return id;
}

std::string host_name() {
  char buf[256] = {};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

// A blocking probe that does not spin a core while it waits (a rank's threads,
// or another rank on the same node, want it): poll every 20 µs for the first 2 ms
// (a short task's answer is seen at once), then back off to 1 ms (a long wait costs
// a thousand wake-ups a second, not a core).
bool probe(int source, int tag, MPI_Status& status, double timeout_seconds = -1.0) {
  const auto t0 = std::chrono::steady_clock::now();
  long sleep_ns = 20000;
  for (;;) {
    int flag = 0;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status);
    if (flag) return true;
    if (timeout_seconds >= 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_seconds)
      return false;
    timespec ts{0, sleep_ns};
    nanosleep(&ts, nullptr);
    if (std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(2))
      sleep_ns = std::min(2 * sleep_ns, 1000000L);
  }
}

std::string receive_bytes(const MPI_Status& status) {
  int n = 0;
  MPI_Get_count(&status, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Recv(bytes.data(), n, MPI_BYTE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return bytes;
}

void send_bytes(int rank, int tag, const std::string& bytes) {
  MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, rank, tag, MPI_COMM_WORLD);
}

}  // namespace

Session::Session(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);  // only the main thread calls MPI
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_active = g_size > 1;
  if (!g_active) {
    MPI_Finalize();
    g_rank = 0;
    g_size = 1;
  }
}

Session::~Session() {
  if (!g_active) return;
  release_workers();
  MPI_Finalize();
}

bool Session::active() { return g_active; }
int Session::rank() { return g_rank; }
int Session::size() { return g_size; }

void Session::release_workers() {
  if (!g_active || g_rank != 0 || g_released) return;
  g_released = true;
  for (int r = 1; r < g_size; ++r) send_bytes(r, kStop, "");
}

void Session::left_work_behind() { g_work_left_behind = true; }
bool Session::work_left_behind() { return g_work_left_behind; }

void Session::abort(int code) {
  if (g_active) MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

void serve(int threads, const std::function<std::string(const std::vector<std::string>&)>& solve_batch) {
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGTERM, &ignore, nullptr);
  sigaction(SIGINT, &ignore, nullptr);
  campaign::ByteWriter hello;
  hello.i64(threads);
  hello.str(host_name());
  hello.i64(static_cast<std::int64_t>(getpid()));
  hello.str(boot_id());
  send_bytes(0, kHello, hello.bytes());
  for (;;) {
    MPI_Status status;
    probe(0, MPI_ANY_TAG, status);
    const std::string bytes = receive_bytes(status);
    if (status.MPI_TAG == kStop) return;
    campaign::ByteReader r(bytes);
    std::vector<std::string> batch(static_cast<std::size_t>(r.i64()));
    for (std::string& task : batch) task = r.str();
    send_bytes(0, kRows, solve_batch(batch));
  }
}

Transport::Transport() {
  if (const char* t = std::getenv("ATTAIN_RANK_TIMEOUT"); t != nullptr && *t != '\0') timeout_seconds_ = std::atof(t);
  layout_.ranks = g_size;
  layout_.threads.assign(g_size, 0);
  layout_.hosts.assign(g_size, "");
  layout_.hosts[0] = host_name();
  layout_.pids.assign(g_size, 0);
  layout_.pids[0] = static_cast<long>(getpid());
  boots_.assign(g_size, "");
  boots_[0] = boot_id();
  since_.assign(g_size, std::chrono::steady_clock::now());
  for (int k = 1; k < g_size; ++k) {
    MPI_Status status;
    if (!probe(MPI_ANY_SOURCE, kHello, status, timeout_seconds_))
      throw RankFailure("a rank did not report for work within " + std::to_string(timeout_seconds_) +
                        " s (ATTAIN_RANK_TIMEOUT)");
    const std::string bytes = receive_bytes(status);
    campaign::ByteReader r(bytes);
    layout_.threads[status.MPI_SOURCE] = static_cast<int>(r.i64());
    layout_.hosts[status.MPI_SOURCE] = r.str();
    layout_.pids[status.MPI_SOURCE] = static_cast<long>(r.i64());
    boots_[status.MPI_SOURCE] = r.str();
  }
}

namespace {
// Whether process `pid` of this host has ended (gone, or a zombie not yet reaped).
bool process_ended(long pid) {
  if (pid <= 0) return false;
  if (kill(static_cast<pid_t>(pid), 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const std::size_t close = line.rfind(')');
  return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';
}
}  // namespace

std::string Transport::ranks_gone() const {
  std::string gone, elsewhere;
  int dead = 0;
  for (int r = 1; r < layout_.ranks; ++r) {
    if (layout_.hosts[r] != layout_.hosts[0] || boots_[r] != boots_[0] || boots_[0].empty()) {
      elsewhere += (elsewhere.empty() ? "" : ", ") + std::to_string(r) + " (" + layout_.hosts[r] + ")";
      continue;
    }
    if (process_ended(layout_.pids[r]) && ++dead)
      gone += (gone.empty() ? "" : ", ") + std::string("rank ") + std::to_string(r) + " (host " + layout_.hosts[r] +
              ", pid " + std::to_string(layout_.pids[r]) + ")";
  }
  std::string text;
  if (!gone.empty())
    text = gone + (dead == 1 ? " has died" : " have died");
  else
    text = "no rank on " + layout_.hosts[0] + " has died";
  if (!elsewhere.empty()) text += "; ranks on other hosts, not visible from rank 0: " + elsewhere;
  return text;
}

void Transport::send_batch(int rank, const std::vector<std::string>& packed_tasks) {
  campaign::ByteWriter w;
  w.i64(static_cast<std::int64_t>(packed_tasks.size()));
  for (const std::string& t : packed_tasks) w.str(t);
  send_bytes(rank, kBatch, w.bytes());
  since_[rank] = std::chrono::steady_clock::now();
}

std::pair<int, std::string> Transport::receive(const std::vector<int>& busy_ranks) {
  for (;;)
    if (auto answer = try_receive(busy_ranks, 1.0)) return std::move(*answer);
}

std::optional<std::pair<int, std::string>> Transport::try_receive(const std::vector<int>& busy_ranks,
                                                                  double wait_seconds) {
  {
    MPI_Status status;
    if (probe(MPI_ANY_SOURCE, kRows, status, wait_seconds))
      return std::make_pair(status.MPI_SOURCE, receive_bytes(status));
    const auto now = std::chrono::steady_clock::now();
    for (int rank : busy_ranks)
      if (std::chrono::duration<double>(now - since_[rank]).count() > timeout_seconds_)
        throw RankFailure("rank " + std::to_string(rank) + " (host " + layout_.hosts[rank] + ") has not answered for " +
                          std::to_string(static_cast<int>(timeout_seconds_)) +
                          " s (ATTAIN_RANK_TIMEOUT): stopping; the journal holds every finished task");
  }
  return std::nullopt;
}

}  // namespace attain::mpi
