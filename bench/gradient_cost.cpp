// For every model at N = 250, 1000 and 4000 control intervals: the time of one
// forward RK4 simulation (J only) and of one gradient (forward + discrete adjoint),
// measured interleaved, with the median ratio, and the time per interval (how the
// cost grows with N). The foundation issue asks for ≤ 3×, the speed issue ≤ 2.5×.
#include <algorithm>
#include <cstdio>
#include <random>

#include "bench/bench_util.hpp"
#include "engine/problems/terminal_problem.hpp"
#include "io/models/model_builder.hpp"
#include "models/plugin_loader.hpp"
#include "models/registry.hpp"

// Usage: bench_gradient_cost [REPETITIONS] [MODEL_LIBRARY.so ...]: the built-in
// models, then those of the libraries (an inline model's is in the cache that
// `attain sweep` names when it compiles one).
int main(int argc, char** argv) {
  using namespace attain;
  const int reps = argc > 1 ? std::atoi(argv[1]) : 7;
  ModelRegistry registry = ModelRegistry::builtin();
  add_model_libraries(registry, std::vector<std::string>(argv + std::min(argc, 2), argv + argc),
                      model_build::this_build());
  std::printf("CPU: %s; 1 RK4 step per interval; median of %d interleaved repetitions\n\n", bench::cpu_name().c_str(),
              reps);
  std::printf(
      "| model | N | forward (µs) | gradient (µs) | gradient / forward | forward per interval (ns) |\n"
      "|---|---:|---:|---:|---:|---:|\n");
  for (const auto& name : registry.names())
    for (const int N : {250, 1000, 4000}) {
      const ModelPtr m = registry.create(name);
      TerminalProblemData d;
      d.model = m;
      d.x0 = m->info().example.x0;
      d.target = m->info().example.target;
      d.grid = {m->info().example.tau, N, 1};
      const TerminalProblem problem(d);
      std::mt19937_64 rng(1);
      std::vector<double> u(problem.num_variables()), g(u.size());
      for (std::size_t k = 0; k < u.size(); ++k) {
        std::uniform_real_distribution<double> dist(problem.lower_bounds()[k], problem.upper_bounds()[k]);
        u[k] = 0.5 * dist(rng);
      }
      Rk4Workspace ws;
      volatile double sink = 0.0;
      auto [tf, tg] = bench::interleaved([&] { sink = sink + problem.cost(u.data(), ws); },
                                         [&] { sink = sink + problem.cost_gradient(u.data(), g.data(), ws); }, reps);
      std::vector<double> ratios;
      for (std::size_t r = 0; r < tf.size(); ++r) ratios.push_back(tg[r] / tf[r]);
      std::printf("| %s | %d | %.1f | %.1f | %.2f | %.1f |\n", name.c_str(), N, 1e6 * bench::median(tf),
                  1e6 * bench::median(tg), bench::median(ratios), 1e9 * bench::median(tf) / N);
    }
  return 0;
}
