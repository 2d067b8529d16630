// The campaign layer's round executor: one parallel loop for every kind of run.
//
// A campaign (a time sweep, a multi-start identification, ...) is a sequence of
// rounds; a round is a list of tasks whose inputs are fixed before it starts. A
// task is made of one or more parts (the time sweep's starting controls; an
// identification start has one), and the work items of a round are its tasks'
// parts, every task's first part before any task's second, so that a round of
// few tasks still keeps every thread busy. The executor owns what every run
// needs and no client should copy: the OpenMP threads with one scratch object
// each, the stop request, the single sink (called once per finished task, never
// concurrently: the single-writer point), the results handed back by a resume
// (taken as done, after the client has checked they are the tasks it plans), per
// task wall and thread-CPU time, and the rule that no exception leaves the
// parallel region. The numbers of a task are a function of the task alone, so a
// round's results do not depend on the thread count or on the order items finish.
//
// A client is a small class (see RoundClient below); it describes how to solve a
// part and how to assemble a task's parts into its result. It is the executor,
// not its clients, that decides where items run: the place where work will be
// spread over MPI ranks.
#pragma once

#include <omp.h>

#include <atomic>
#include <chrono>
#include <concepts>
#include <exception>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/thread_clock.hpp"
#include "sweeps/campaign/task_status.hpp"

namespace attain::campaign {

// Asked before each work item, from any thread: true ends the run, which then
// throws RunStopped once the items under way are finished.
using StopRequest = std::function<bool()>;

using attain::thread_cpu_seconds;

// What a client provides. Part: one part's outcome; Result: a TaskRecord (id,
// status, timing) with the task's numbers; Scratch: per-thread working memory
// (an RK4 workspace, CVODES memory), made once per thread and round.
template <class C>
concept RoundClient = requires(const C& c, const typename C::Task& task, typename C::Scratch& scratch,
                               const typename C::Part& part, std::vector<std::optional<typename C::Part>>& parts,
                               const typename C::Result& result) {
  requires std::derived_from<typename C::Result, TaskRecord>;
  { c.task_id(task) } -> std::convertible_to<int>;
  { c.parts(task) } -> std::convertible_to<int>;  // at least 1
  { c.make_scratch() } -> std::same_as<typename C::Scratch>;
  // Must not depend on which thread runs it, nor on other parts of the round.
  { c.solve_part(task, 0, scratch) } -> std::same_as<typename C::Part>;
  // True: the task's later parts cannot change its result and need not run (they
  // reach assemble as nullopt; the ones begun before this was known still arrive).
  { c.settles(part) } -> std::convertible_to<bool>;
  // The task's result from its parts, in part order; the executor fills in the timing.
  { c.assemble(task, parts, scratch) } -> std::same_as<typename C::Result>;
  // A result kept by an interrupted run under this task's id: throws InputError
  // when it is not this task (the spec or the plan changed).
  c.check_resumed(task, result);
};

// Whole tasks solved elsewhere — on other MPI ranks (io/mpi). The executor hands
// over a round's packed tasks (Client::pack_task) and receives their results, in
// any order, on the calling thread.
template <class Result>
class RemoteSolver {
 public:
  virtual ~RemoteSolver() = default;
  // done(k, result) for each packed_tasks[k] as it finishes; stop() is asked while
  // waiting. Throws (naming the rank) when a rank fails or falls silent.
  virtual void solve(const std::vector<std::string>& packed_tasks, const std::function<void(std::size_t, Result)>& done,
                     const StopRequest& stop) = 0;
};

template <class Result>
class Campaign {
 public:
  using Sink = std::function<void(const Result&)>;

  struct Options {
    int threads = 1;
    Sink sink;                                    // may be empty
    const std::vector<Result>* resume = nullptr;  // rows of an interrupted run, any order
    StopRequest stop;                             // may be empty
    RemoteSolver<Result>* remote = nullptr;       // set: tasks are solved there, not on these threads
    // Keep each thread's scratch from round to round (a worker rank's many small
    // rounds: CVODES memory is made once per thread, not once per batch).
    bool keep_scratch = false;
  };

  explicit Campaign(Options options) : options_(std::move(options)) {
    ATTAIN_ASSERT(options_.threads >= 1, "the thread count is validated by the options");
    if (options_.resume != nullptr)
      for (const Result& r : *options_.resume) resumed_.emplace(r.id, &r);
  }

  // Solves a round's tasks; returns their results in task order.
  template <RoundClient Client>
  requires std::same_as<typename Client::Result, Result> std::vector<Result> run_round(
      const Client& client, const std::vector<typename Client::Task>& tasks);

  [[nodiscard]] int rounds() const { return rounds_; }
  [[nodiscard]] int finished_tasks() const { return finished_; }  // in the rounds so far, resumed ones included

 private:
  Options options_;
  std::map<int, const Result*> resumed_;
  int rounds_ = 0;
  int finished_ = 0;
  std::vector<std::shared_ptr<void>> kept_scratch_;  // per thread, when options_.keep_scratch
};

template <class Result>
template <RoundClient Client>
requires std::same_as<typename Client::Result, Result> std::vector<Result> Campaign<Result>::run_round(
    const Client& client, const std::vector<typename Client::Task>& tasks) {
  using Part = typename Client::Part;
  const int count = static_cast<int>(tasks.size());
  std::vector<Result> done(count);
  std::vector<char> is_resumed(count, 0);
  std::vector<std::vector<std::optional<Part>>> parts(count);
  std::vector<std::vector<double>> part_wall(count), part_cpu(count);
  // Per task: the first part that settled it, and how many parts are still to come.
  auto first_settled = std::make_unique<std::atomic<int>[]>(count);
  auto remaining = std::make_unique<std::atomic<int>[]>(count);
  std::size_t most = 0;
  for (int i = 0; i < count; ++i) {
    const auto it = resumed_.find(client.task_id(tasks[i]));
    if (it != resumed_.end()) {
      client.check_resumed(tasks[i], *it->second);
      done[i] = *it->second;
      is_resumed[i] = 1;
      continue;
    }
    const int p = client.parts(tasks[i]);
    ATTAIN_ASSERT(p >= 1, "every task has a part");
    parts[i].resize(p);
    part_wall[i].assign(p, 0.0);
    part_cpu[i].assign(p, 0.0);
    first_settled[i] = std::numeric_limits<int>::max();
    remaining[i] = p;
    most = std::max(most, static_cast<std::size_t>(p));
  }
  std::vector<std::pair<int, int>> items;  // (task, part), every task's part j before any part j + 1
  for (std::size_t j = 0; j < most; ++j)
    for (int i = 0; i < count; ++i)
      if (!is_resumed[i] && j < parts[i].size()) items.emplace_back(i, static_cast<int>(j));

  if constexpr (requires(const typename Client::Task& t) { client.pack_task(t); }) {
    if (options_.remote != nullptr) {
      // Whole tasks go out (a task's parts then run on the remote rank's threads); the
      // results, pure functions of their tasks, are the ones the threads here would give.
      std::vector<std::string> packed;
      std::vector<int> index;
      for (int i = 0; i < count; ++i)
        if (!is_resumed[i]) {
          packed.push_back(client.pack_task(tasks[i]));
          index.push_back(i);
        }
      bool stop_asked = false;
      options_.remote->solve(
          packed,
          [&](std::size_t k, Result r) {
            done[index[k]] = std::move(r);
            if (options_.sink) options_.sink(done[index[k]]);
          },
          [&] { return stop_asked = stop_asked || (options_.stop && options_.stop()); });
      if (stop_asked)
        throw RunStopped("the run was stopped after " + std::to_string(finished_) + " tasks of earlier rounds");
      ++rounds_;
      finished_ += count;
      return done;
    }
  } else {
    ATTAIN_ASSERT(options_.remote == nullptr, "this kind of task cannot be solved on other ranks");
  }

  const int work = static_cast<int>(items.size());
  std::atomic<bool> stopped{false};
  std::exception_ptr error;  // the first exception a client let out; rethrown after the loop
  using Scratch = typename Client::Scratch;
  if (options_.keep_scratch) kept_scratch_.resize(static_cast<std::size_t>(options_.threads));
#pragma omp parallel num_threads(options_.threads)
  {
    std::shared_ptr<Scratch> scratch;
    try {
      if (options_.keep_scratch) {
        std::shared_ptr<void>& kept = kept_scratch_[static_cast<std::size_t>(omp_get_thread_num())];
        if (!kept) kept = std::make_shared<Scratch>(client.make_scratch());
        scratch = std::static_pointer_cast<Scratch>(kept);
      } else {
        scratch = std::make_shared<Scratch>(client.make_scratch());
      }
    } catch (...) {
#pragma omp critical(attain_campaign_error)
      if (!error) error = std::current_exception();
      stopped.store(true, std::memory_order_relaxed);
    }
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < work; ++k) {
      if (stopped.load(std::memory_order_relaxed) || (options_.stop && options_.stop())) {
        stopped.store(true, std::memory_order_relaxed);
        continue;  // no exception may leave the parallel region
      }
      const auto [i, j] = items[k];
      try {
        if (first_settled[i].load(std::memory_order_acquire) > j) {
          const auto wall0 = std::chrono::steady_clock::now();
          const double cpu0 = thread_cpu_seconds();
          parts[i][j].emplace(client.solve_part(tasks[i], j, *scratch));
          part_wall[i][j] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
          part_cpu[i][j] = thread_cpu_seconds() - cpu0;
          if (client.settles(*parts[i][j])) {
            int seen = first_settled[i].load(std::memory_order_relaxed);
            while (j < seen && !first_settled[i].compare_exchange_weak(seen, j, std::memory_order_acq_rel)) {
            }
          }
        }
        // The last item of task i: every part of i is written (acq_rel orders them).
        if (remaining[i].fetch_sub(1, std::memory_order_acq_rel) == 1) {
          const auto wall0 = std::chrono::steady_clock::now();
          const double cpu0 = thread_cpu_seconds();
          double wall = 0.0, cpu = 0.0;
          for (std::size_t q = 0; q < parts[i].size(); ++q) wall += part_wall[i][q], cpu += part_cpu[i][q];
          Result r = client.assemble(tasks[i], parts[i], *scratch);
          r.wall_seconds = wall + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
          r.cpu_seconds = cpu + (thread_cpu_seconds() - cpu0);
          done[i] = std::move(r);
          if (options_.sink) {
            // No exception may leave a critical section (GCC terminates): catch it inside.
            std::exception_ptr sink_error;
#pragma omp critical(attain_campaign_sink)
            {
              try {
                options_.sink(done[i]);
              } catch (...) {
                sink_error = std::current_exception();
              }
            }
            if (sink_error) std::rethrow_exception(sink_error);
          }
        }
      } catch (...) {
#pragma omp critical(attain_campaign_error)
        if (!error) error = std::current_exception();
        stopped.store(true, std::memory_order_relaxed);
      }
    }
  }
  if (error) std::rethrow_exception(error);
  if (stopped) throw RunStopped("the run was stopped after " + std::to_string(finished_) + " tasks of earlier rounds");
  ++rounds_;
  finished_ += count;
  return done;
}

}  // namespace attain::campaign
