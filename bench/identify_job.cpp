// The robot's 5-parameter identification (noise-free synthetic data, 200 samples)
// from many starts: wall time on 2 and 1 threads (same run, so a ratio), the share
// of starts reaching J < 1e-10, and each local method's share and time per start.
// The thread comparison is the median of REPETITIONS interleaved pairs (1, 2 threads).
// Then the integrators (Dormand–Prince, CVODES Adams, CVODES BDF) and the local
// methods (lm, lbfgs, cg), each on 1 and 2 threads. Last, the study of two experiments
// (specs/identify_robot_two_experiments.toml: two integrations per evaluation) against the
// one experiment, STARTS starts each on 2 threads, interleaved.
// Usage: bench_identify_job [STARTS] [STARTS_PER_METHOD] [REPETITIONS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench/bench_util.hpp"
#include "io/data/observations.hpp"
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
  spec::IdentifySpec s = data::read_identify_study(
      std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_cylindrical_robot.toml", ModelRegistry::builtin());
  MultiStartConfig c = s.config;
  std::printf("CPU: %s; cylindrical robot, 5 parameters, %zu samples, noise-free\n\n", bench::cpu_name().c_str(),
              c.problem.experiments[0].data.t.size());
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
  std::printf(
      "%d starts (%s; median of %d interleaved pairs): 2 threads %.2f s, 1 thread %.2f s, "
      "speed-up %.2fx; J < 1e-10: %.1f %%\n\n",
      starts, std::string(to_string(c.method)).c_str(), reps, bench::median(t2), bench::median(t1),
      bench::median(ratio), 100.0 * converged);
  // Each integrator and each local method on 1 and 2 threads, interleaved, the
  // medians; as rates (starts per second), so the slow CVODES runs use fewer starts.
  struct Variant {
    std::string name;
    MultiStartConfig config;
    std::vector<double> one, two, ratio;
    MultiStartOutcome last;
  };
  auto measure = [&](std::vector<Variant>& variants) {
    for (int r = 0; r < reps; ++r)
      for (Variant& v : variants) {
        v.config.threads = 1;
        const Run a = run(v.config);
        v.config.threads = 2;
        Run b = run(v.config);
        v.one.push_back(a.seconds);
        v.two.push_back(b.seconds);
        v.ratio.push_back(a.seconds / b.seconds);
        v.last = std::move(b.outcome);
      }
  };
  auto integrator = [&](const char* name, bool dopri5, bool bdf, int n) {
    Variant v{name, s.config, {}, {}, {}, {}};
    v.config.starts = n;
    v.config.problem.cvodes.dopri5 = dopri5;
    v.config.problem.cvodes.bdf = v.config.problem.cvodes.newton = bdf;
    return v;
  };
  const int slow_starts = std::max(20, starts / 5);
  std::vector<Variant> integrators{integrator("dopri5 (the spec's)", true, false, starts),
                                   integrator("cvodes_adams (fixed point)", false, false, slow_starts),
                                   integrator("cvodes_bdf (Newton)", false, true, slow_starts)};
  measure(integrators);
  std::printf(
      "| integrator (lm, rtol 1e-8; median of %d interleaved) | starts | starts/s, 1 thread | starts/s, 2 threads "
      "| speed-up | J < 1e-10 | best J |\n|---|---:|---:|---:|---:|---:|---:|\n",
      reps);
  for (const Variant& v : integrators)
    std::printf("| %s | %d | %.0f | %.0f | %.2fx | %.1f %% | %.2e |\n", v.name.c_str(), v.config.starts,
                v.config.starts / bench::median(v.one), v.config.starts / bench::median(v.two), bench::median(v.ratio),
                100.0 * share_converged(v.last), v.last.best_cost);
  std::printf("\n");
  {
    spec::IdentifySpec study = data::read_identify_study(
        std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_robot_two_experiments.toml", ModelRegistry::builtin());
    std::vector<Variant> designs{{"one experiment (identify_cylindrical_robot)", s.config, {}, {}, {}, {}},
                                 {"two experiments (identify_robot_two_experiments)", study.config, {}, {}, {}, {}}};
    std::vector<double> cost_ratio;
    for (int r = 0; r < reps; ++r) {
      double seconds[2];
      for (int k = 0; k < 2; ++k) {
        Variant& v = designs[k];
        v.config.starts = starts;
        v.config.threads = 2;
        Run b = run(v.config);
        v.two.push_back(b.seconds);
        seconds[k] = b.seconds;
        v.last = std::move(b.outcome);
      }
      cost_ratio.push_back(seconds[1] / seconds[0]);
    }
    std::printf(
        "| design (lm, %d starts, 2 threads; median of %d interleaved) | samples | s | J < 1e-10 | rank |\n"
        "|---|---:|---:|---:|---:|\n",
        starts, reps);
    for (const Variant& v : designs) {
      std::size_t samples = 0;
      for (const Experiment& x : v.config.problem.experiments) samples += x.data.t.size();
      std::printf("| %s | %zu | %.3f | %.1f %% | %d |\n", v.name.c_str(), samples, bench::median(v.two),
                  100.0 * share_converged(v.last), v.last.identifiability.rank);
    }
    std::printf("\nTwo experiments cost %.2fx one (median of the interleaved ratios).\n\n", bench::median(cost_ratio));
  }
  std::vector<Variant> methods;
  for (OptimizerMethod m : {OptimizerMethod::kProjectedLm, OptimizerMethod::kLbfgsb, OptimizerMethod::kThesisCg}) {
    Variant v{std::string(to_string(m)), s.config, {}, {}, {}, {}};
    v.config.starts = per_method;
    v.config.method = m;
    methods.push_back(std::move(v));
  }
  measure(methods);
  std::printf(
      "| local method (the spec's integrator) | starts | J < 1e-10 | starts/s, 1 thread | starts/s, 2 threads | "
      "speed-up | evaluations per start |\n|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Variant& v : methods) {
    long ev = 0;
    for (const auto& st : v.last.starts) ev += st.evaluations;
    std::printf("| %s | %d | %.0f %% | %.1f | %.1f | %.2fx | %.0f |\n", v.name.c_str(), per_method,
                100.0 * share_converged(v.last), per_method / bench::median(v.one), per_method / bench::median(v.two),
                bench::median(v.ratio), static_cast<double>(ev) / per_method);
  }
  return 0;
}
