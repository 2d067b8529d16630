// What keeping the per-iteration traces costs, on the benchmark jobs as a user
// runs them (2 threads, every task journaled): the robot's sweep job and its
// identification from many starts, each with the traces on and off, interleaved,
// median of REPETITIONS pairs. Also the traces' size in the journal.
// Usage: bench_trace_cost [STARTS] [REPETITIONS]
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bench/bench_util.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "io/spec/sweep_spec.hpp"
#include "io/store/result_rows.hpp"

namespace {

using namespace attain;

template <class F>
double seconds(F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Pair {
  std::vector<double> on, off;
  double bytes_on = 0, bytes_off = 0;
  long long entries = 0;
};

void report(const char* job, const Pair& p, int reps) {
  const double on = bench::median(p.on), off = bench::median(p.off);
  std::printf("| %s | %.3f | %.3f | %+.1f %% | %lld | %.1f | %.1f |\n", job, off, on, 100.0 * (on / off - 1.0),
              p.entries, p.bytes_off / 1e6, p.bytes_on / 1e6);
  (void)reps;
}

}  // namespace

int main(int argc, char** argv) {
  const int starts = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 5;
  const std::string dir = std::string(ATTAIN_SOURCE_DIR) + "/specs/";
  const std::string jpath = "/tmp/attain_bench_trace_" + std::to_string(::getpid()) + ".h5.partial";
  std::printf("CPU: %s; 2 threads, every task journaled; median of %d interleaved pairs\n\n", bench::cpu_name().c_str(),
              reps);
  std::printf(
      "| job | traces off, s | traces on, s | cost | trace entries | journal off, MB | journal on, MB |\n"
      "|---|---:|---:|---:|---:|---:|---:|\n");

  {
    const spec::SweepSpec s = spec::read_sweep_spec(dir + "cylindrical_robot.toml", ModelRegistry::builtin());
    TimeSweepConfig c = s.config;
    c.threads = 2;
    const ModelInfo& info = c.problem.model->info();
    const store::SweepDims dims{info.num_states(), info.num_controls(), c.problem.grid.intervals};
    Pair p;
    for (int r = 0; r < 2 * reps; ++r) {
      const bool on = r % 2 == 1;
      c.solve.optimizer.record_trace = on;
      SweepOutcome o;
      const double t = seconds([&] {
        store::SweepJournal journal(jpath, store::sweep_journal_header(s.text, info.name, "grid", "lm", dims, on),
                                    store::tau_result_schema(dims), {});
        o = run_time_sweep(c, [&](const TauResult& row) { journal.append(row); });
        journal.close();
      });
      (on ? p.on : p.off).push_back(t);
      (on ? p.bytes_on : p.bytes_off) = static_cast<double>(std::filesystem::file_size(jpath));
      if (on) {
        p.entries = 0;
        for (const TauResult& row : o.tasks) p.entries += static_cast<long long>(row.trace.entries());
      }
    }
    report("robot sweep (74 terminal problems)", p, reps);
  }
  {
    const spec::IdentifySpec s =
        data::read_identify_study(dir + "identify_cylindrical_robot.toml", ModelRegistry::builtin());
    MultiStartConfig c = s.config;
    c.threads = 2;
    c.starts = starts;
    const int q = static_cast<int>(c.problem.estimated.size());
    Pair p;
    for (int r = 0; r < 2 * reps; ++r) {
      const bool on = r % 2 == 1;
      c.optimizer.record_trace = on;
      MultiStartOutcome o;
      const double t = seconds([&] {
        store::IdentifyJournal journal(jpath, store::identify_journal_header(s.text, s.model, "lm", q, on),
                                       store::start_result_schema(q), {});
        o = run_multistart(c, [&](const StartResult& row) { journal.append(row); });
        journal.close();
      });
      (on ? p.on : p.off).push_back(t);
      (on ? p.bytes_on : p.bytes_off) = static_cast<double>(std::filesystem::file_size(jpath));
      if (on) {
        p.entries = 0;
        for (const StartResult& row : o.starts) p.entries += static_cast<long long>(row.trace.entries());
      }
    }
    const std::string job = "robot identification (" + std::to_string(starts) + " starts)";
    report(job.c_str(), p, reps);
  }
  std::remove(jpath.c_str());
  return 0;
}
