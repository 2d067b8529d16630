// The thesis's CG against L-BFGS-B on the cylindrical robot's terminal problems,
// from the same starting controls: evaluations, time and the J reached.
// Usage: bench_terminal_solvers [N] [tau ...]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "bench/bench_util.hpp"
#include "engine/problems/terminal_solve.hpp"
#include "models/registry.hpp"

int main(int argc, char** argv) {
  using namespace attain;
  const int N = argc > 1 ? std::atoi(argv[1]) : 1000;
  std::vector<double> taus;
  for (int i = 2; i < argc; ++i) taus.push_back(std::atof(argv[i]));
  if (taus.empty()) taus = {1.0, 1.1, 1.15, 1.17, 1.2, 1.3};
  const ModelPtr m = ModelRegistry::builtin().create("cylindrical_robot");
  std::printf("CPU: %s; cylindrical robot, N = %d, start u = 0, floor J ≤ 5e-11 (φ ≤ 1e-5)\n\n",
              bench::cpu_name().c_str(), N);
  std::printf("| τ | method | stop | iterations | evaluations | J | seconds |\n|---|---|---|---:|---:|---:|---:|\n");
  for (double tau : taus) {
    TerminalProblemData d;
    d.model = m;
    d.x0 = m->info().example.x0;
    d.target = m->info().example.target;
    d.grid = {tau, N, 1};
    const TerminalProblem problem(d);
    for (OptimizerMethod method :
         {OptimizerMethod::kLbfgsb, OptimizerMethod::kThesisCg, OptimizerMethod::kProjectedLm}) {
      TerminalSolveOptions o;
      o.method = method;
      o.optimizer.cost_floor = 5e-11;
      o.optimizer.max_evaluations = 50000;
      o.optimizer.max_iterations = 20000;
      Rk4Workspace ws;
      const auto t0 = std::chrono::steady_clock::now();
      const TerminalSolution s = solve_terminal(problem, std::vector<double>(problem.num_variables(), 0.0), o, ws);
      const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("| %.3f | %s | %s | %d | %d | %.3e | %.3f |\n", tau, std::string(to_string(method)).c_str(),
                  std::string(to_string(s.summary.reason)).c_str(), s.summary.iterations, s.summary.evaluations(),
                  s.cost, dt);
    }
  }
}
