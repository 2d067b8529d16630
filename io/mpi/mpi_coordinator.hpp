// Rank 0's side of a run across ranks: the RemoteSolver the round executor uses.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "io/mpi/mpi_run.hpp"
#include "io/mpi/row_codec.hpp"
#include "sweeps/campaign/round_executor.hpp"

namespace attain::mpi {

// The transport, not templated (mpi_run.cpp): batches out, packed rows back.
class Transport {
 public:
  Transport();  // collects every worker's hello
  [[nodiscard]] const RunLayout& layout() const { return layout_; }
  void send_batch(int rank, const std::vector<std::string>& packed_tasks);
  // Waits for the next answer from any rank: its rank and packed rows. Throws
  // naming a rank that has had work for longer than the timeout without answering
  // (ATTAIN_RANK_TIMEOUT seconds, default 3600).
  std::pair<int, std::string> receive(const std::vector<int>& busy_ranks);

 private:
  RunLayout layout_;
  std::vector<std::chrono::steady_clock::time_point> since_;
  double timeout_seconds_ = 3600.0;
};

template <class Row>
class Coordinator final : public campaign::RemoteSolver<Row> {
 public:
  Coordinator(Transport& transport, store::Schema<Row> schema, std::function<int(const Row&)> id_of)
      : transport_(transport), schema_(std::move(schema)), id_of_(std::move(id_of)) {}

  void solve(const std::vector<std::string>& packed_tasks, const std::function<void(std::size_t, Row)>& done,
             const campaign::StopRequest& stop) override {
    const RunLayout& layout = transport_.layout();
    std::deque<std::size_t> pending;
    for (std::size_t k = 0; k < packed_tasks.size(); ++k) pending.push_back(k);
    std::vector<std::vector<std::size_t>> in_flight(layout.ranks);
    auto feed = [&](int rank) {
      if (stop && stop()) pending.clear();  // no new work once a stop is asked; what runs finishes
      std::vector<std::string> batch;
      while (!pending.empty() && static_cast<int>(batch.size()) < layout.threads[rank]) {
        in_flight[rank].push_back(pending.front());
        batch.push_back(packed_tasks[pending.front()]);
        pending.pop_front();
      }
      if (!batch.empty()) transport_.send_batch(rank, batch);
    };
    for (int rank = 1; rank < layout.ranks; ++rank) feed(rank);
    for (;;) {
      std::vector<int> busy;
      for (int rank = 1; rank < layout.ranks; ++rank)
        if (!in_flight[rank].empty()) busy.push_back(rank);
      if (busy.empty()) break;
      auto [rank, bytes] = transport_.receive(busy);
      std::vector<Row> rows = unpack_rows(schema_, bytes);
      ATTAIN_ASSERT(rows.size() == in_flight[rank].size(), "a rank answered with another number of rows");
      for (std::size_t j = 0; j < rows.size(); ++j) {
        task_rank_.emplace_back(id_of_(rows[j]), rank);
        done(in_flight[rank][j], std::move(rows[j]));
      }
      in_flight[rank].clear();
      feed(rank);
    }
  }

  // (task id, rank) of every task solved so far.
  [[nodiscard]] const std::vector<std::pair<int, int>>& task_ranks() const { return task_rank_; }

 private:
  Transport& transport_;
  store::Schema<Row> schema_;
  std::function<int(const Row&)> id_of_;
  std::vector<std::pair<int, int>> task_rank_;
};

}  // namespace attain::mpi
