// A parameter sweep's parallel efficiency against a single sweep's, measured as a
// user runs them: each repetition runs, interleaved, one grid point's sweep alone
// on 1 and 2 threads, and the whole grid pooled on 1 and 2 threads, and the grid
// point by point (each a single sweep on 2 threads, as a user would without
// pooling). Efficiency = T(1 thread) / (2 T(2 threads)); medians of the
// repetitions. Default: specs/cylindrical_robot_load.toml thinned to every 5th
// grid value (11 loads, 0 to 10 kg).
// Usage: bench_parameter_sweep_job [SPEC] [REPETITIONS] [KEEP_EVERY]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench/bench_util.hpp"
#include "io/spec/sweep_spec.hpp"
#include "sweeps/parameter_sweep.hpp"

namespace {

using namespace attain;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

bool same(const ParameterSweepOutcome& a, const ParameterSweepOutcome& b) {
  if (a.points.size() != b.points.size()) return false;
  for (std::size_t p = 0; p < a.points.size(); ++p) {
    const SweepOutcome &x = a.points[p].sweep, &y = b.points[p].sweep;
    if (x.tau_star != y.tau_star || x.tasks.size() != y.tasks.size()) return false;
    for (std::size_t k = 0; k < x.tasks.size(); ++k)
      if (x.tasks[k].J != y.tasks[k].J) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path =
      argc > 1 && *argv[1] != '\0' ? argv[1] : std::string(ATTAIN_SOURCE_DIR) + "/specs/cylindrical_robot_load.toml";
  const int reps = argc > 2 ? std::atoi(argv[2]) : 3;
  const int keep = argc > 3 ? std::atoi(argv[3]) : 5;
  const spec::SweepSpec s = spec::read_sweep_spec(path, ModelRegistry::builtin());
  if (!s.parameter_sweep) {
    std::fprintf(stderr, "%s has no [parameter_sweep]\n", path.c_str());
    return 2;
  }
  ParameterSweepConfig grid = spec::parameter_sweep_config(s);
  for (SweptAxis& a : grid.grid.axes) {  // thinned, both ends kept
    std::vector<double> v;
    for (std::size_t k = 0; k < a.values.size(); k += static_cast<std::size_t>(std::max(keep, 1)))
      v.push_back(a.values[k]);
    if (v.back() != a.values.back()) v.push_back(a.values.back());
    a.values = v;
  }
  const auto points = grid.grid.size();
  const TimeSweepConfig single_base = grid.grid.config_at(grid.base, points / 2);
  std::printf("CPU: %s; spec %s thinned to %lld grid points; N = %d; %d repetitions\n\n", bench::cpu_name().c_str(),
              path.c_str(), static_cast<long long>(points), grid.base.problem.grid.intervals, reps);

  std::vector<double> single1, single2, pooled1, pooled2, one_by_one2, eff_single, eff_pooled;
  bool identical = true;
  std::int64_t tasks = 0;
  int rounds1 = 0, rounds2 = 0;
  for (int r = 0; r < reps; ++r) {
    TimeSweepConfig c = single_base;
    c.threads = 1;
    auto t0 = clock_type::now();
    (void)run_time_sweep(c);
    single1.push_back(seconds_since(t0));
    c.threads = 2;
    t0 = clock_type::now();
    (void)run_time_sweep(c);
    single2.push_back(seconds_since(t0));

    ParameterSweepConfig g = grid;
    g.base.threads = 1;
    t0 = clock_type::now();
    const ParameterSweepOutcome a = run_parameter_sweep(g);
    pooled1.push_back(seconds_since(t0));
    g.base.threads = 2;
    t0 = clock_type::now();
    const ParameterSweepOutcome b = run_parameter_sweep(g);
    pooled2.push_back(seconds_since(t0));
    identical = identical && same(a, b);
    tasks = b.tasks;
    rounds1 = a.rounds;
    rounds2 = b.rounds;

    t0 = clock_type::now();
    for (std::int64_t p = 0; p < points; ++p) {
      TimeSweepConfig one = grid.grid.config_at(grid.base, p);
      one.threads = 2;
      (void)run_time_sweep(one);
    }
    one_by_one2.push_back(seconds_since(t0));
    eff_single.push_back(single1.back() / (2.0 * single2.back()));
    eff_pooled.push_back(pooled1.back() / (2.0 * pooled2.back()));
  }
  std::printf("| run | 1 thread s | 2 threads s | speed-up | parallel efficiency |\n|---|---:|---:|---:|---:|\n");
  std::printf("| one grid point's sweep (%s) | %.3f | %.3f | %.2fx | %.0f%% |\n",
              grid.grid.describe(points / 2).c_str(), bench::median(single1), bench::median(single2),
              bench::median(single1) / bench::median(single2), 100.0 * bench::median(eff_single));
  std::printf("| the grid, pooled (%lld points, %lld terminal problems) | %.3f | %.3f | %.2fx | %.0f%% |\n",
              static_cast<long long>(points), static_cast<long long>(tasks), bench::median(pooled1),
              bench::median(pooled2), bench::median(pooled1) / bench::median(pooled2),
              100.0 * bench::median(eff_pooled));
  std::printf("| the grid, point by point (each on 2 threads) | | %.3f | | |\n\n", bench::median(one_by_one2));
  std::printf(
      "Pooled rounds: %d (and %d on 1 thread: the rounds do not depend on the threads); results on 1 and 2 "
      "threads identical: %s\n",
      rounds2, rounds1, identical ? "yes" : "NO");
  return identical ? 0 : 1;
}
