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
#include "sweeps/campaign/task_status.hpp"

namespace attain::campaign {
template <class Result>
class RemoteSolver;
}
#include "sweeps/identification/identifiability.hpp"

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
  // The best estimate re-solved at this integrator rtol (refined_estimate.hpp); 0: not.
  double refine_rtol = 1e-12;
  int threads = 1;

  void validate() const;  // InputError naming the field
};

// One start's local solve; its id, status and timing are the TaskRecord's.
struct StartResult : TaskRecord {
  std::vector<double> alpha0;  // the starting point
  std::vector<double> alpha;   // the estimate (empty when the start failed before it had one)
  double cost = std::numeric_limits<double>::quiet_NaN();
  double cost0 = std::numeric_limits<double>::quiet_NaN();  // J at the starting point
  int iterations = 0;
  int evaluations = 0;           // of J (every evaluation computes J)
  int gradient_evaluations = 0;  // of which also ∇J (or r and S = ∂r/∂θ)
  // At the estimate, on the search scale θ (empty when the start failed): ∇J = Sᵀr
  // (q) and the Gauss–Newton Hessian SᵀS (q × q, row-major), from the residual
  // Jacobian the solve computes there anyway.
  std::vector<double> gradient;
  std::vector<double> hessian;
};

struct MultiStartOutcome {
  std::vector<StartResult> starts;  // by start id
  std::vector<int> optimum;         // per start: 0 = best optimum, -1 = failed
  int best_start = -1;
  double best_cost = std::numeric_limits<double>::quiet_NaN();
  int optima = 0;  // how many distinct optima
  int starts_at_best = 0;
  IdentifiabilityReport identifiability;  // at the best start, w.r.t. θ
  // A study of several experiments: what each alone determines at the best start, over
  // the parameters that act on it (its model parameters and initial states; not σ), by
  // experiment. Empty for one experiment, whose report is the study's.
  std::vector<IdentifiabilityReport> experiment_identifiability;
  std::vector<std::vector<int>> experiment_columns;  // the estimated parameters each one's report is over
  // The design's rank over the same unknowns (the noise levels left out, as the experiments'
  // reports leave them): what the experiments' ranks compare with. -1 for one experiment.
  int design_rank = -1;
};

// The model integrated at the best estimate, to draw it against the data: per
// experiment, on a fine grid over [0, its last data time] and at its data times.
struct ExperimentFit {
  std::vector<double> t;          // the fine grid
  std::vector<double> x;          // t.size() × n
  std::vector<double> x_at_data;  // data times × n
  std::vector<double> y;          // the observables on the fine grid, t.size() × ny (= x without h)
  std::vector<double> y_at_data;  // and at the data times
};
struct IdentificationFit {
  int start = -1;  // the start whose estimate it is; -1: none (no best start, or it cannot be integrated)
  std::vector<ExperimentFit> experiments;
};
IdentificationFit compute_fit(const IdentificationProblemData& problem, const MultiStartOutcome& outcome);

// The starts on the optimiser's search scale θ (α, or ln α for a log-scale
// parameter), as pyPESTO keeps them: the box, and per start x0 and x (NaN where
// the start has no estimate).
struct SearchScaleView {
  std::vector<double> lower, upper;
  std::vector<std::vector<double>> x0, x;
};
SearchScaleView search_scale_view(const IdentificationProblemData& problem, const MultiStartOutcome& outcome);

// Called once per finished start, never concurrently.
using StartSink = std::function<void(const StartResult&)>;

// resume: starts finished by an interrupted run of the same config (any order):
// they are taken as they are, the others are solved.
// stop: asked before each start, from any thread; true ends the run with RunStopped
// once the starts under way are finished.
// remote: solve the starts on other MPI ranks (io/mpi) instead of these threads.
MultiStartOutcome run_multistart(const MultiStartConfig& config, const StartSink& sink = {},
                                 const std::vector<StartResult>* resume = nullptr,
                                 const std::function<bool()>& stop = {},
                                 campaign::RemoteSolver<StartResult>* remote = nullptr);

// What a remote rank does with the starts it is sent: solves each batch on
// config.threads threads, keeping the problem and each thread's CVODES memory.
class StartServer {
 public:
  explicit StartServer(const MultiStartConfig& config);
  ~StartServer();
  std::vector<StartResult> solve(const std::vector<std::string>& packed);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace attain
