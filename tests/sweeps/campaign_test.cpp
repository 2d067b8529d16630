// The round executor with a client that solves nothing: determinism over thread
// counts, the settle-and-skip rule, the single sink, resume, the stop request,
// and exceptions that must not leave the parallel region.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "sweeps/campaign/round_executor.hpp"

namespace attain::campaign {
namespace {

struct FakeResult : TaskRecord {
  double value = 0.0;
  int kept_part = -1;
  int parts_seen = 0;
};

struct FakeTask {
  int id = 0;
  std::vector<double> part_values;  // a value ≤ 0 settles the task
};

// Each part returns its value after a delay that depends on the item (so the
// finishing order differs from the item order); the result is the first part that
// settled, else the least value.
class FakeClient {
 public:
  using Task = FakeTask;
  using Part = double;
  using Result = FakeResult;
  using Scratch = int;

  mutable std::atomic<int> solved{0};
  int throw_at_task = -1;

  int task_id(const FakeTask& t) const { return t.id; }
  int parts(const FakeTask& t) const { return static_cast<int>(t.part_values.size()); }
  int make_scratch() const { return 0; }
  double solve_part(const FakeTask& t, int part, int& scratch) const {
    ++scratch;
    ++solved;
    if (t.id == throw_at_task) throw std::runtime_error("a bug in a client");
    std::this_thread::sleep_for(std::chrono::microseconds(((t.id * 7 + part * 13) % 5) * 200));
    return t.part_values[part];
  }
  bool settles(const double& v) const { return v <= 0.0; }
  FakeResult assemble(const FakeTask& t, std::vector<std::optional<double>>& parts, int&) const {
    FakeResult r;
    r.id = t.id;
    r.status = TaskStatus::finished(StopReason::kCostChange);
    bool have = false;
    for (std::size_t j = 0; j < parts.size(); ++j) {
      if (!parts[j]) continue;
      ++r.parts_seen;
      if (!have || *parts[j] < r.value) {
        have = true;
        r.value = *parts[j];
        r.kept_part = static_cast<int>(j);
      }
      if (r.value <= 0.0) break;
    }
    return r;
  }
  void check_resumed(const FakeTask& t, const FakeResult& r) const {
    if (r.value < -100.0) throw InputError("cannot resume task " + std::to_string(t.id));
  }
};

std::vector<FakeTask> tasks() {
  std::vector<FakeTask> ts;
  for (int i = 0; i < 12; ++i) ts.push_back({i, {3.0 + i, i % 3 == 0 ? -1.0 : 2.0 + i, 1.0 * i, 0.5}});
  return ts;
}

TEST(RoundExecutor, ResultsDoNotDependOnTheThreadCount) {
  std::vector<std::vector<FakeResult>> runs;
  std::vector<double> round_seconds;
  const std::vector<int> thread_counts = {1, 2, 4};
  for (int threads : thread_counts) {
    FakeClient client;
    Campaign<FakeResult> c({threads, {}, nullptr, {}});
    const auto t0 = std::chrono::steady_clock::now();
    runs.push_back(c.run_round(client, tasks()));
    round_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    EXPECT_EQ(c.rounds(), 1);
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& run = runs[k];
    ASSERT_EQ(run.size(), 12u);
    for (std::size_t i = 0; i < run.size(); ++i) {
      EXPECT_EQ(run[i].id, static_cast<int>(i));  // in task order, whatever finished first
      EXPECT_EQ(run[i].value, runs[0][i].value);
      EXPECT_EQ(run[i].kept_part, runs[0][i].kept_part);
      // A task's own time: at least its first part's sleep (always solved), at most
      // what its parts could take side by side within the round.
      const double first_part_sleep = ((static_cast<int>(i) * 7) % 5) * 200e-6;
      EXPECT_GE(run[i].wall_seconds, first_part_sleep) << "task " << i;
      EXPECT_LE(run[i].wall_seconds, thread_counts[k] * round_seconds[k]) << "task " << i;
    }
  }
  // Task 0: parts 3, -1, 0, 0.5 → the first that settled (part 1), not the least.
  EXPECT_EQ(runs[0][0].kept_part, 1);
  EXPECT_EQ(runs[0][0].value, -1.0);
  // Task 4: 7, 6, 4, 0.5 → the least.
  EXPECT_EQ(runs[0][4].kept_part, 3);
}

TEST(RoundExecutor, PartsAfterTheOneThatSettledAreSkippedWithOneThread) {
  FakeClient client;
  Campaign<FakeResult> c({1, {}, nullptr, {}});
  const auto r = c.run_round(client, {{0, {-1.0, 5.0, 6.0}}});
  EXPECT_EQ(client.solved.load(), 1);  // parts 1 and 2 never ran
  EXPECT_EQ(r[0].parts_seen, 1);
}

TEST(RoundExecutor, TheSinkSeesEveryTaskOnceAndNeverConcurrently) {
  FakeClient client;
  std::atomic<int> inside{0}, calls{0};
  bool overlapped = false;
  std::vector<int> seen(12, 0);
  Campaign<FakeResult> c({2,
                          [&](const FakeResult& r) {
                            if (inside.fetch_add(1) != 0) overlapped = true;
                            ++seen[r.id];
                            ++calls;
                            std::this_thread::sleep_for(std::chrono::microseconds(300));
                            inside.fetch_sub(1);
                          },
                          nullptr,
                          {}});
  (void)c.run_round(client, tasks());
  EXPECT_FALSE(overlapped);
  EXPECT_EQ(calls.load(), 12);
  for (int s : seen) EXPECT_EQ(s, 1);
}

TEST(RoundExecutor, ResumedTasksAreTakenAsDoneAndChecked) {
  FakeClient first;
  Campaign<FakeResult> full({2, {}, nullptr, {}});
  const std::vector<FakeResult> all = full.run_round(first, tasks());
  const std::vector<FakeResult> kept(all.begin(), all.begin() + 5);  // an interrupted run's rows

  FakeClient second;
  int sunk = 0;
  Campaign<FakeResult> resumed({2, [&](const FakeResult&) { ++sunk; }, &kept, {}});
  const std::vector<FakeResult> again = resumed.run_round(second, tasks());
  EXPECT_EQ(sunk, 7);  // only the tasks solved now reach the sink
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(again[i].value, all[i].value);

  std::vector<FakeResult> bad = kept;
  bad[2].value = -1000.0;  // a row the client refuses
  Campaign<FakeResult> refused({2, {}, &bad, {}});
  FakeClient third;
  EXPECT_THROW((void)refused.run_round(third, tasks()), InputError);
  EXPECT_EQ(third.solved.load(), 0);  // refused before any work
}

TEST(RoundExecutor, AStopRequestEndsTheRoundWithRunStopped) {
  FakeClient client;
  std::atomic<int> asked{0};
  Campaign<FakeResult> c({2, {}, nullptr, [&] { return ++asked > 3; }});
  EXPECT_THROW((void)c.run_round(client, tasks()), RunStopped);
  EXPECT_LE(client.solved.load(), 4);
}

TEST(RoundExecutor, AClientExceptionReachesTheCallerNotTerminate) {
  FakeClient client;
  client.throw_at_task = 5;
  Campaign<FakeResult> c({2, {}, nullptr, {}});
  EXPECT_THROW((void)c.run_round(client, tasks()), std::runtime_error);
}

TEST(RoundExecutor, ASinkThatThrowsReachesTheCaller) {
  FakeClient client;
  Campaign<FakeResult> c({2,
                          [](const FakeResult& r) {
                            if (r.id == 3) throw std::runtime_error("the sink failed");
                          },
                          nullptr,
                          {}});
  EXPECT_THROW((void)c.run_round(client, tasks()), std::runtime_error);
}

TEST(TaskStatus, TextAndRecordRoundTrip) {
  const TaskStatus ok = TaskStatus::finished(StopReason::kCostFloor);
  EXPECT_EQ(ok.kind, TaskKind::kOk);
  EXPECT_EQ(ok.text(), "ok: cost_floor");
  const TaskStatus stopped = TaskStatus::finished(StopReason::kIterationLimit);
  EXPECT_EQ(stopped.kind, TaskKind::kStopped);
  EXPECT_EQ(stopped.text(), "stopped: iteration_limit");
  const TaskStatus failed = TaskStatus::failure("CVODES: too much work");
  EXPECT_EQ(failed.text(), "failed: CVODES: too much work");
  for (const TaskStatus& s : {ok, stopped, failed}) {
    const TaskStatus back = TaskStatus::from_record(s.failed(), static_cast<int>(s.reason), s.text());
    EXPECT_EQ(back.kind, s.kind);
    EXPECT_EQ(back.reason, s.reason);
    EXPECT_EQ(back.text(), s.text());
  }
  EXPECT_EQ(TaskStatus::failure(std::string(2000, 'x')).text().size(), kMaxStatusLength);
  // Cut at a character boundary: "τ" is two bytes, and half of one is not UTF-8.
  std::string taus;
  while (taus.size() < 1000) taus += "τ";
  const std::string cut = TaskStatus::failure("x" + taus).text();  // "failed: x" is 9 bytes: 500 splits a τ
  EXPECT_EQ(cut.size(), kMaxStatusLength - 1);
  EXPECT_EQ(cut.substr(cut.size() - 2), "τ");
  EXPECT_THROW((void)TaskStatus::from_record(false, 99, "ok"), InputError);
}

}  // namespace
}  // namespace attain::campaign
