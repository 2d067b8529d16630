// Rank 0's side of a run across ranks: the RemoteSolver the round executor uses.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "io/mpi/mpi_run.hpp"
#include "io/mpi/row_codec.hpp"
#include "io/store/results_file.hpp"
#include "sweeps/campaign/round_executor.hpp"

namespace attain::mpi {

// The transport, not templated (mpi_run.cpp): batches out, packed rows back.
class Transport {
 public:
  Transport();  // collects every worker's hello
  [[nodiscard]] const RunLayout& layout() const { return layout_; }
  // Which workers on rank 0's host have ended, by their pids ("rank 2 (host h, pid
  // 123) has died"); ranks on other hosts are listed as not visible from here.
  [[nodiscard]] std::string ranks_gone() const;
  void send_batch(int rank, const std::vector<std::string>& packed_tasks);
  // Waits for the next answer from any rank: its rank and packed rows. Throws
  // naming a rank that has had work for longer than the timeout without answering
  // (ATTAIN_RANK_TIMEOUT seconds, default 3600).
  std::pair<int, std::string> receive(const std::vector<int>& busy_ranks);
  // The same, waiting at most wait_seconds: nullopt when nothing came.
  std::optional<std::pair<int, std::string>> try_receive(const std::vector<int>& busy_ranks, double wait_seconds);

 private:
  RunLayout layout_;
  std::vector<std::string> boots_;  // per rank: its machine's boot id (ranks_gone)
  std::vector<std::chrono::steady_clock::time_point> since_;
  double timeout_seconds_ = 3600.0;
};

// Rank 0 solves tasks too, on a thread of its own with its --threads (MPI stays
// on the main thread: MPI_THREAD_FUNNELED), taking batches from the same queue
// as the other ranks; the main thread hands out work, collects rows and calls
// the executor back.
template <class Row>
class Coordinator final : public campaign::RemoteSolver<Row> {
 public:
  using LocalSolve = std::function<std::vector<Row>(const std::vector<std::string>&)>;

  Coordinator(Transport& transport, store::Schema<Row> schema, LocalSolve local_solve, int local_threads)
      : transport_(transport),
        schema_(std::move(schema)),
        local_solve_(std::move(local_solve)),
        local_threads_(std::max(1, local_threads)) {}

  void solve(const std::vector<std::string>& packed_tasks, const std::function<void(std::size_t, Row)>& done,
             const campaign::StopRequest& stop) override {
    const RunLayout& layout = transport_.layout();
    std::mutex mutex;  // guards pending, local_rows, local_error, local_busy
    std::deque<std::size_t> pending;
    for (std::size_t k = 0; k < packed_tasks.size(); ++k) pending.push_back(k);
    std::vector<std::pair<std::size_t, Row>> local_rows;
    std::exception_ptr local_error;
    bool local_busy = false, finished = false;
    std::condition_variable wake;

    // Rank 0's own share: batches from the front of the queue, as any rank's.
    std::thread local([&] {
      for (;;) {
        std::vector<std::size_t> mine;
        std::vector<std::string> batch;
        {
          std::unique_lock lock(mutex);
          wake.wait(lock, [&] { return finished || !pending.empty(); });
          if (pending.empty()) return;
          while (!pending.empty() && static_cast<int>(mine.size()) < local_threads_) {
            mine.push_back(pending.front());
            batch.push_back(packed_tasks[pending.front()]);
            pending.pop_front();
          }
          local_busy = true;
        }
        try {
          std::vector<Row> rows = local_solve_(batch);
          std::lock_guard lock(mutex);
          for (std::size_t j = 0; j < rows.size(); ++j) local_rows.emplace_back(mine[j], std::move(rows[j]));
          local_busy = false;
        } catch (...) {
          std::lock_guard lock(mutex);
          local_error = std::current_exception();
          local_busy = false;
          pending.clear();
          return;
        }
      }
    });
    auto finish_local = [&] {
      {
        std::lock_guard lock(mutex);
        finished = true;
      }
      wake.notify_all();
      local.join();
    };

    std::vector<std::vector<std::size_t>> in_flight(layout.ranks);
    auto feed = [&](int rank) {
      std::vector<std::string> batch;
      {
        std::lock_guard lock(mutex);
        if (stop && stop()) pending.clear();  // no new work once a stop is asked; what runs finishes
        while (!pending.empty() && static_cast<int>(batch.size()) < layout.threads[rank]) {
          in_flight[rank].push_back(pending.back());  // the back: the local thread takes the front
          batch.push_back(packed_tasks[pending.back()]);
          pending.pop_back();
        }
      }
      if (!batch.empty()) transport_.send_batch(rank, batch);
    };
    // Once a stop is asked, the batches out on other ranks are waited for a moment
    // and then left (their tasks are solved again on --resume): a rank that has died
    // never answers, and mpirun kills rank 0 a second after its SIGTERM.
    std::optional<std::chrono::steady_clock::time_point> stopping_since;
    try {
      for (int rank = 1; rank < layout.ranks; ++rank) feed(rank);
      wake.notify_all();
      for (;;) {
        // Rows rank 0 has solved meanwhile.
        std::vector<std::pair<std::size_t, Row>> rows;
        bool local_idle = false, nothing_pending = false;
        const bool stop_asked = stop && stop();
        {
          std::lock_guard lock(mutex);
          rows.swap(local_rows);
          if (local_error) std::rethrow_exception(local_error);
          if (stop_asked) pending.clear();
          local_idle = !local_busy;
          nothing_pending = pending.empty();
        }
        if (stop_asked && !stopping_since) {
          stopping_since = std::chrono::steady_clock::now();
          if (on_stop_) on_stop_();
        }
        for (auto& [k, row] : rows) {
          task_rank_.emplace_back(row.id, 0);
          done(k, std::move(row));
        }
        std::vector<int> busy;
        for (int rank = 1; rank < layout.ranks; ++rank)
          if (!in_flight[rank].empty()) busy.push_back(rank);
        if (stopping_since && !busy.empty() &&
            std::chrono::steady_clock::now() - *stopping_since > std::chrono::milliseconds(250)) {
          busy.clear();
          Session::left_work_behind();
        }
        if (busy.empty() && local_idle && nothing_pending && rows.empty()) {
          std::lock_guard lock(mutex);
          if (local_rows.empty() && !local_busy && pending.empty()) break;
          continue;
        }
        auto answer = transport_.try_receive(busy, 0.005);
        if (!answer) continue;
        auto& [rank, bytes] = *answer;
        std::vector<Row> remote = unpack_rows(schema_, bytes);
        ATTAIN_ASSERT(remote.size() == in_flight[rank].size(), "a rank answered with another number of rows");
        for (std::size_t j = 0; j < remote.size(); ++j) {
          task_rank_.emplace_back(remote[j].id, rank);
          done(in_flight[rank][j], std::move(remote[j]));
        }
        in_flight[rank].clear();
        feed(rank);
      }
    } catch (...) {
      {
        std::lock_guard lock(mutex);
        pending.clear();
      }
      finish_local();
      throw;
    }
    finish_local();
  }

  // Called once, on the main thread, when the run is first asked to stop.
  void set_on_stop(std::function<void()> on_stop) { on_stop_ = std::move(on_stop); }

  // (task id, rank) of every task solved so far.
  [[nodiscard]] const std::vector<std::pair<int, int>>& task_ranks() const { return task_rank_; }

 private:
  Transport& transport_;
  store::Schema<Row> schema_;
  LocalSolve local_solve_;
  int local_threads_;
  std::function<void()> on_stop_;
  std::vector<std::pair<int, int>> task_rank_;
};

// What a command does across ranks, once for every kind of run: a worker rank
// serves batches with its Server and is done; rank 0 makes the transport, its own
// Server and the coordinator, and records the layout in the run's provenance.
template <class Row, class Server>
class RankedRun {
 public:
  // On a worker rank: serves until rank 0 says stop, and returns true.
  template <class Config>
  static bool serve_if_worker(const store::Schema<Row>& schema, const Config& config, int threads) {
    if (!Session::active() || Session::rank() == 0) return false;
    Server server(config);
    serve(threads, [&](const std::vector<std::string>& batch) { return pack_rows(schema, server.solve(batch)); });
    return true;
  }

  // On rank 0 of a run across ranks; otherwise inert (remote() is null).
  template <class Config>
  RankedRun(const store::Schema<Row>& schema, const Config& config, int threads) : threads_(threads) {
    if (!Session::active()) return;
    transport_ = std::make_unique<Transport>();
    server_ = std::make_unique<Server>(config);
    coordinator_ = std::make_unique<Coordinator<Row>>(
        *transport_, schema, [this](const std::vector<std::string>& batch) { return server_->solve(batch); }, threads);
  }

  [[nodiscard]] campaign::RemoteSolver<Row>* remote() { return coordinator_.get(); }

  // on_stop(ranks_gone) once when the run is asked to stop; ranks_gone says which
  // workers on this host have ended (Transport::ranks_gone).
  void set_on_stop(std::function<void(const std::string&)> on_stop) {
    if (!coordinator_) return;
    coordinator_->set_on_stop([this, on_stop = std::move(on_stop)] { on_stop(transport_->ranks_gone()); });
  }

  // Releases the workers and writes ranks, threads, hosts and each task's rank into `run`.
  void record(store::RunInfo& run, std::size_t tasks) {
    if (!coordinator_) return;
    Session::release_workers();
    run.ranks = transport_->layout().ranks;
    run.rank_threads = transport_->layout().threads;
    run.rank_threads[0] = threads_;
    run.rank_hosts = transport_->layout().hosts;
    run.task_rank.assign(tasks, -1);
    for (const auto& [id, rank] : coordinator_->task_ranks())
      if (id >= 0 && id < static_cast<int>(tasks)) run.task_rank[id] = rank;
  }

 private:
  int threads_;
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<Server> server_;
  std::unique_ptr<Coordinator<Row>> coordinator_;
};

}  // namespace attain::mpi
