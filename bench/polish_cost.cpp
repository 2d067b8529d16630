// What the polish of τ* (issue #16) costs against the sweep it polishes: for each
// shipped time-optimal spec, the sweep on 2 threads and then its polish (one thread),
// repeated and interleaved, medians; the ratio polish / sweep is the number to watch
// (the bound: at most 1). Also the polished τ* and the certificate's verdict.
// Usage: bench_polish_cost [REPETITIONS]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench/bench_util.hpp"
#include "io/spec/sweep_spec.hpp"
#include "models/registry.hpp"
#include "sweeps/time_sweep/polish.hpp"

int main(int argc, char** argv) {
  using namespace attain;
  const int reps = argc > 1 ? std::atoi(argv[1]) : 5;
  std::printf("CPU: %s; %d repetitions, medians; the sweep on 2 threads, the polish on one\n\n",
              bench::cpu_name().c_str(), reps);
  std::printf(
      "| spec | sweep s | polish s | polish / sweep | polished tau* | certified |\n|---|---|---|---|---|---|\n");
  for (const char* name : {"cylindrical_robot", "two_link_arm_a", "two_link_arm_b", "two_link_arm_c",
                           "double_integrator", "harmonic_oscillator"}) {
    spec::SweepSpec s =
        spec::read_sweep_spec(std::string(ATTAIN_SOURCE_DIR) + "/specs/" + name + ".toml", ModelRegistry::builtin());
    s.config.threads = 2;
    std::vector<double> sweep_s, polish_s, ratio;
    PolishResult last;
    for (int r = 0; r < reps; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const SweepOutcome o = run_time_sweep(s.config);
      const auto t1 = std::chrono::steady_clock::now();
      last = polish_minimum_time(s.config, o);
      const auto t2 = std::chrono::steady_clock::now();
      sweep_s.push_back(std::chrono::duration<double>(t1 - t0).count());
      polish_s.push_back(std::chrono::duration<double>(t2 - t1).count());
      ratio.push_back(polish_s.back() / sweep_s.back());
    }
    std::printf("| %s | %.3f | %.3f | %.2f | %.9f | %s |\n", name, bench::median(sweep_s), bench::median(polish_s),
                bench::median(ratio), last.tau,
                last.polished ? (last.certificate.certified ? "yes" : "no") : last.status.c_str());
  }
  return 0;
}
