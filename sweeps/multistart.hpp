// Multi-start identification: S starting points drawn in the parameter box (a
// scrambled Sobol sequence, a Latin hypercube or uniform), each solved by a local
// method on the thread pool; then the starts are grouped into optima and the
// best optimum's identifiability is analysed (rank of S, the non-identifiable
// directions, the spread of each parameter over the starts that fit equally well).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "engine/optim/optimizer.hpp"
#include "engine/problems/identification_problem.hpp"
#include "engine/problems/terminal_solve.hpp"
#include "sweeps/identifiability.hpp"

namespace attain {

struct MultiStartConfig {
  IdentificationProblemData problem;
  int starts = 100;
  std::string sampler = "sobol";  // "sobol" | "lhs" | "uniform"
  std::uint64_t seed = 1;
  OptimizerMethod method = OptimizerMethod::kProjectedLm;
  OptimizerOptions optimizer;
  double cost_tolerance = 1e-3;      // starts whose costs agree to this (relative) …
  double cost_floor = 1e-8;          // below it costs differ by noise: |ΔJ| ≤ tol·max(J, floor)
  double distance_tolerance = 1e-2;  // in the box scaled to [0, 1] per parameter
  double rank_tolerance = 1e-8;      // singular values below this · s_max count as zero
  int threads = 1;

  void validate() const;  // InputError naming the field
};

struct StartResult {
  int id = 0;
  std::vector<double> alpha0;  // the starting point
  std::vector<double> alpha;   // the estimate
  double cost = std::numeric_limits<double>::quiet_NaN();
  bool failed = false;
  StopReason reason = StopReason::kNumericalFailure;
  std::string status;  // "ok: …", "stopped: …" or "failed: …"
  int iterations = 0;
  int evaluations = 0;
  double wall_seconds = 0.0, cpu_seconds = 0.0;
};

struct MultiStartOutcome {
  std::vector<StartResult> starts;  // by start id
  std::vector<int> optimum;         // per start: 0 = best optimum, -1 = failed
  int best_start = -1;
  double best_cost = std::numeric_limits<double>::quiet_NaN();
  int optima = 0;                   // how many distinct optima
  int starts_at_best = 0;
  IdentifiabilityReport identifiability;  // at the best start, w.r.t. θ
};

// Called once per finished start, never concurrently.
using StartSink = std::function<void(const StartResult&)>;

// resume: starts finished by an interrupted run of the same config (any order):
// they are taken as they are, the others are solved.
// stop: asked before each start, from any thread; true ends the run with RunStopped
// once the starts under way are finished.
MultiStartOutcome run_multistart(const MultiStartConfig& config, const StartSink& sink = {},
                                 const std::vector<StartResult>* resume = nullptr,
                                 const std::function<bool()>& stop = {});

}  // namespace attain
