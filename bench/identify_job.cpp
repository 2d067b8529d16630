// The robot's 5-parameter identification (noise-free synthetic data, 200 samples)
// from many starts: wall time on 2 and 1 threads (same run, so a ratio), the share
// of starts reaching J < 1e-10, and each local method's share and time per start.
// The thread comparison is the median of REPETITIONS interleaved pairs (1, 2 threads).
// Then the integrators (CVODES Adams, CVODES BDF, Dormand–Prince) on the same starts.
// Usage: bench_identify_job [STARTS] [STARTS_PER_METHOD] [REPETITIONS]
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench/bench_util.hpp"
#include "io/spec/identify_spec.hpp"

namespace {

using namespace attain;

struct Run {
  double seconds;
  MultiStartOutcome outcome;
};

Run run(const MultiStartConfig& c) {
  const auto t0 = std::chrono::steady_clock::now();
  MultiStartOutcome o = run_multistart(c);
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), std::move(o)};
}

double share_converged(const MultiStartOutcome& o) {
  int good = 0;
  for (const auto& s : o.starts) good += !s.status.failed() && s.cost < 1e-10;
  return static_cast<double>(good) / static_cast<double>(o.starts.size());
}

}  // namespace

int main(int argc, char** argv) {
  const int starts = argc > 1 ? std::atoi(argv[1]) : 1000;
  const int per_method = argc > 2 ? std::atoi(argv[2]) : 40;
  const int reps = argc > 3 ? std::atoi(argv[3]) : 3;
  spec::IdentifySpec s = spec::read_identify_spec(
      std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_cylindrical_robot.toml", ModelRegistry::builtin());
  MultiStartConfig c = s.config;
  std::printf("CPU: %s; cylindrical robot, 5 parameters, %zu samples, noise-free\n\n", bench::cpu_name().c_str(),
              c.problem.data.t.size());
  c.starts = starts;
  std::vector<double> t1, t2, ratio;
  double converged = 0.0;
  for (int r = 0; r < reps; ++r) {
    c.threads = 1;
    const Run one = run(c);
    c.threads = 2;
    const Run two = run(c);
    t1.push_back(one.seconds);
    t2.push_back(two.seconds);
    ratio.push_back(one.seconds / two.seconds);
    converged = share_converged(two.outcome);
  }
  std::printf("%d starts (%s; median of %d interleaved pairs): 2 threads %.2f s, 1 thread %.2f s, "
              "speed-up %.2fx; J < 1e-10: %.1f %%\n\n",
              starts, std::string(to_string(c.method)).c_str(), reps, bench::median(t2), bench::median(t1),
              bench::median(ratio), 100.0 * converged);
  // The integrators on the same starts, 2 threads, interleaved: CVODES as the spec has
  // it (Adams, fixed point), CVODES BDF with Newton, Dormand–Prince 5(4); rtol 1e-8.
  {
    struct Variant {
      const char* name;
      bool dopri5, bdf, newton;
      int threads;
      std::vector<double> seconds;
      MultiStartOutcome last;
    };
    std::vector<Variant> variants{{"cvodes_adams (fixed point)", false, false, false, 2, {}, {}},
                                  {"cvodes_bdf (Newton)", false, true, true, 2, {}, {}},
                                  {"dopri5", true, false, false, 2, {}, {}},
                                  {"dopri5, 1 thread", true, false, false, 1, {}, {}}};
    MultiStartConfig v = c;
    for (int r = 0; r < reps; ++r)
      for (Variant& var : variants) {
        v.threads = var.threads;
        v.problem.cvodes.dopri5 = var.dopri5;
        v.problem.cvodes.bdf = var.bdf;
        v.problem.cvodes.newton = var.newton;
        Run run_v = run(v);
        var.seconds.push_back(run_v.seconds);
        var.last = std::move(run_v.outcome);
      }
    std::printf("| integrator (2 threads unless said, median of %d interleaved) | starts per second | J < 1e-10 | "
                "best J | vs the spec's |\n|---|---:|---:|---:|---:|\n", reps);
    const double base = bench::median(variants[0].seconds);
    for (const Variant& var : variants)
      std::printf("| %s | %.0f | %.1f %% | %.2e | %.2fx |\n", var.name, starts / bench::median(var.seconds),
                  100.0 * share_converged(var.last), var.last.best_cost, base / bench::median(var.seconds));
    std::printf("\nDormand–Prince, 2 threads against 1 (the engine alone, no journal): %.2fx\n\n",
                bench::median(variants[3].seconds) / bench::median(variants[2].seconds));
  }
  std::printf("| method | starts | J < 1e-10 | seconds per start (1 thread) | evaluations per start |\n|---|---:|---:|---:|---:|\n");
  c.starts = per_method;
  for (OptimizerMethod m : {OptimizerMethod::kProjectedLm, OptimizerMethod::kLbfgsb, OptimizerMethod::kThesisCg}) {
    c.method = m;
    const Run r = run(c);
    long ev = 0;
    for (const auto& st : r.outcome.starts) ev += st.evaluations;
    std::printf("| %s | %d | %.0f %% | %.3f | %.0f |\n", std::string(to_string(m)).c_str(), per_method,
                100.0 * share_converged(r.outcome), r.seconds / per_method, static_cast<double>(ev) / per_method);
  }
  return 0;
}
