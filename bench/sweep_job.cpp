// The sweep job of a spec (default: specs/cylindrical_robot.toml), measured as a
// user runs it: wall time on 1 and 2 threads interleaved (the speed-up is a ratio
// inside one run), then the three optimisers (lm, lbfgs, cg) and the grid against
// the thesis's sequential search on the same problem.
// Usage: bench_sweep_job [SPEC] [REPETITIONS]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

#include "bench/bench_util.hpp"
#include "io/spec/sweep_spec.hpp"
#include "io/store/result_rows.hpp"

namespace {

using namespace attain;

struct Run {
  double seconds;
  SweepOutcome outcome;
};

Run run(const TimeSweepConfig& c, store::SweepJournal* journal = nullptr) {
  const auto t0 = std::chrono::steady_clock::now();
  TaskSink sink;
  if (journal != nullptr) sink = [journal](const TauResult& r) { journal->append(r); };
  SweepOutcome o = run_time_sweep(c, sink);
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), std::move(o)};
}

double task_seconds(const SweepOutcome& o) {
  double s = 0.0;
  for (const auto& t : o.tasks) s += t.wall_seconds;
  return s;
}

long evaluations(const SweepOutcome& o) {
  long e = 0;
  for (const auto& t : o.tasks) e += t.evaluations;
  return e;
}

bool same(const SweepOutcome& a, const SweepOutcome& b) {
  if (a.tasks.size() != b.tasks.size() || a.tau_star != b.tau_star) return false;
  for (std::size_t i = 0; i < a.tasks.size(); ++i)
    if (a.tasks[i].J != b.tasks[i].J || a.tasks[i].u != b.tasks[i].u) return false;
  return true;
}

void row(const char* label, const Run& r) {
  std::printf("| %s | %.3f | %zu | %ld | %.6f |\n", label, r.seconds, r.outcome.tasks.size(), evaluations(r.outcome),
              r.outcome.reached ? r.outcome.tau_star : r.outcome.tau_at_phi_min);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 && argv[1][0] != '\0' ? argv[1] : std::string(ATTAIN_SOURCE_DIR) + "/specs/cylindrical_robot.toml";
  const int reps = argc > 2 ? std::atoi(argv[2]) : 3;
  spec::SweepSpec s = spec::read_sweep_spec(path, ModelRegistry::builtin());
  TimeSweepConfig c = s.config;
  std::printf("CPU: %s; spec %s; N = %d (grid at N = %d), %d grid points, refine_to %g\n\n", bench::cpu_name().c_str(),
              path.c_str(), c.problem.grid.intervals, c.coarse_intervals, c.points, c.refine_to);

  std::vector<double> t1, t2, ratio, work1, work2;
  bool identical = true;
  Run first{};
  for (int r = 0; r < reps; ++r) {
    c.threads = 1;
    Run a = run(c);
    c.threads = 2;
    Run b = run(c);
    identical = identical && same(a.outcome, b.outcome);
    t1.push_back(a.seconds);
    t2.push_back(b.seconds);
    ratio.push_back(a.seconds / b.seconds);
    work1.push_back(task_seconds(a.outcome));
    work2.push_back(task_seconds(b.outcome));
    if (r == 0) first = std::move(b);
  }
  std::printf(
      "Threads (median of %d interleaved pairs): 1 thread %.3f s, 2 threads %.3f s, "
      "speed-up %.2fx; results identical: %s\n\n",
      reps, bench::median(t1), bench::median(t2), bench::median(ratio), identical ? "yes" : "NO");
  // The terminal problems' own time, summed: what is left of the wall time on one
  // thread is serial (planning, the optimal trajectory); a larger sum on two threads
  // means each problem ran slower beside the other (shared caches, clock).
  std::printf("Terminal problems' summed time: 1 thread %.3f s, 2 threads %.3f s\n\n", bench::median(work1),
              bench::median(work2));

  // The journal's cost: the same job with and without every task appended and flushed.
  {
    std::vector<double> with, without;
    const ModelInfo& info = c.problem.model->info();
    const store::SweepDims dims{info.num_states(), info.num_controls(), c.problem.grid.intervals};
    const store::JournalHeader h =
        store::sweep_journal_header(s.text, info.name, "grid", std::string(to_string(c.solve.method)), dims);
    const std::string jpath = "/tmp/attain_bench_journal_" + std::to_string(::getpid()) + ".h5.partial";
    for (int r = 0; r < reps; ++r) {
      without.push_back(run(c).seconds);
      store::SweepJournal journal(jpath, h, store::tau_result_schema(dims), {});
      with.push_back(run(c, &journal).seconds);
    }
    std::remove(jpath.c_str());
    std::printf("Journal (2 threads, median of %d interleaved pairs): without %.3f s, with %.3f s (%+.1f%%)\n\n", reps,
                bench::median(without), bench::median(with),
                100.0 * (bench::median(with) / bench::median(without) - 1.0));
  }

  std::printf(
      "| run (2 threads) | wall s | terminal problems | evaluations | tau* (or tau0) |\n|---|---:|---:|---:|---:|\n");
  c.threads = 2;
  for (OptimizerMethod m : {OptimizerMethod::kProjectedLm, OptimizerMethod::kLbfgsb, OptimizerMethod::kThesisCg}) {
    c.solve.method = m;
    const std::string label = "grid, " + std::string(to_string(m));
    if (m == s.config.solve.method)
      row(label.c_str(), first);
    else
      row(label.c_str(), run(c));
  }
  c.solve.method = s.config.solve.method;
  c.strategy = SweepStrategy::kThesis;
  const std::string label = "thesis strategy, " + std::string(to_string(c.solve.method)) + " (sequential)";
  row(label.c_str(), run(c));
  return identical ? 0 : 1;
}
