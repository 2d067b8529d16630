// Bound-constrained minimisers used by the terminal and identification problems.
// Every solve returns a summary saying why it stopped.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace attain {

// The function to minimise over a box. Either call may return +inf (the model
// blew up); the optimisers then treat the point as infeasible.
class BoxObjective {
 public:
  virtual ~BoxObjective() = default;
  virtual double cost(const double* x) = 0;
  virtual double cost_gradient(const double* x, double* grad) = 0;
};

// A least-squares function J(x) = ½‖r(x)‖² with few residuals, over a box.
class BoxLeastSquares {
 public:
  virtual ~BoxLeastSquares() = default;
  [[nodiscard]] virtual int num_residuals() const = 0;
  virtual double cost(const double* x) = 0;  // ½‖r‖², +inf when infeasible
  // r (num_residuals) and S = ∂r/∂x (num_residuals × n, row-major); returns ½‖r‖².
  virtual double residual_jacobian(const double* x, double* r, double* S) = 0;
};

// The numbers are stored (pyPESTO's exitflag, docs/results.md): append, never reorder.
enum class StopReason {
  kCostChange,         // |ΔJ| ≤ δ·max(|J|, 1) between iterations (thesis Step 6.iii)
  kProjectedGradient,  // ‖projected gradient‖∞ ≤ tolerance (thesis Step 6.2)
  kCostFloor,          // J ≤ floor: the target is reached to the accuracy asked for
  kIterationLimit,
  kEvaluationLimit,
  kLineSearchFailure,  // no step along the search direction lowers J
  kNumericalFailure,   // the cost is not finite at the starting point
};

std::string_view to_string(StopReason r);
// Converged: the result is a (local) minimum, or the floor was reached.
bool is_converged(StopReason r);

struct OptimizerOptions {
  int max_iterations = 3000;
  int max_evaluations = 20000;           // cost + gradient evaluations
  double cost_change_tolerance = 1e-14;  // δ, relative to max(|J|, 1)
  double projected_gradient_tolerance = 1e-12;
  double cost_floor = 0.0;  // stop as soon as J ≤ floor
  int lbfgs_memory = 10;
  // A record per accepted iterate in OptimizerSummary::trace (the start is
  // iteration 0); with record_iterates also the iterate itself. Off, nothing is
  // computed for it: the solve is the same either way, bit for bit.
  bool record_trace = true;
  bool record_iterates = false;

  // Checks every field; InputError names it as `table.key` ("solver.max_iterations").
  void validate(const std::string& table) const;
};

// One accepted iterate of a solve, as the thesis's Tables 3.1–4.3 list them.
struct IterationRecord {
  int iteration = 0;
  double cost = 0.0;
  // ‖∇J‖∞ with the components that push a variable out of an active bound zeroed
  // (what the optimisers' projected-gradient test measures), in the optimiser's variables.
  double projected_gradient = 0.0;
  double step = 0.0;            // ‖x_k − x_{k−1}‖₂ in the optimiser's variables (0 at the start)
  int evaluations = 0;          // cost + gradient evaluations so far
  double thread_seconds = 0.0;  // thread CPU time since the solve began
};

struct OptimizerSummary {
  StopReason reason = StopReason::kNumericalFailure;
  double cost = 0.0;
  int iterations = 0;
  int cost_evaluations = 0;            // J only (line-search trials)
  int gradient_evaluations = 0;        // J and ∇J
  std::string message;                 // the optimiser's own words, for the record
  std::vector<IterationRecord> trace;  // with OptimizerOptions::record_trace
  std::vector<double> iterates;        // with record_iterates: trace.size() × n, row-major
  double thread_seconds = 0.0;         // the whole solve's thread CPU time, with record_trace

  [[nodiscard]] int evaluations() const { return cost_evaluations + gradient_evaluations; }
};

// The stop rules every optimiser shares: J at the floor, the iteration and the
// evaluation limits. Sets summary.reason and returns true when one applies.
bool stop_at_floor_or_limit(double J, const OptimizerOptions& options, OptimizerSummary& summary);

// ‖g‖∞ over the variables not held by a bound: x at its lower bound with g > 0, or
// at its upper bound with g < 0, is held.
double projected_gradient_norm(const double* x, const double* g, const std::vector<double>& lower,
                               const std::vector<double>& upper);

// What the optimisers call to keep their trace: a no-op unless options.record_trace.
class IterationTracer {
 public:
  IterationTracer(const OptimizerOptions& options, std::size_t n);
  [[nodiscard]] bool on() const { return on_; }
  // The iterate x with cost J and projected gradient pg; iteration and evaluations from s.
  void record(OptimizerSummary& s, double J, double pg, const double* x);
  void finish(OptimizerSummary& s) const;  // the solve's thread time

 private:
  bool on_ = false, iterates_ = false;
  std::size_t n_ = 0;
  std::vector<double> last_;
  double t0_ = 0.0;
};

// L-BFGS-B 3.0 (Zhu, Byrd, Lu, Nocedal; Morales & Nocedal 2011), Debian's
// liblbfgsb, through its reverse-communication entry point. x: start in, result out.
OptimizerSummary minimize_lbfgsb(BoxObjective& f, const std::vector<double>& lower, const std::vector<double>& upper,
                                 std::vector<double>& x, const OptimizerOptions& options);

// The thesis's method (chapter II §2.5, Appendix A): conjugate gradient with the
// Fletcher–Reeves ratio s_n = −g_n + (‖g_n‖²/‖g_{n−1}‖²) s_{n−1}, iterates clipped to
// the bounds (Step 6), the step from Lagrange cubic interpolation through four
// trial steps, and a restart along −g whenever s is not a descent direction.
OptimizerSummary minimize_thesis_cg(BoxObjective& f, const std::vector<double>& lower, const std::vector<double>& upper,
                                    std::vector<double>& x, const OptimizerOptions& options);

// Projected Levenberg–Marquardt for least squares with fewer residuals than
// variables (Kanzow, Yamashita & Fukushima 2004): on the variables not held by an
// active bound, the step is −S_Fᵀ(S_F S_Fᵀ + μI)⁻¹ r — an n × n solve, the
// minimum-norm Gauss–Newton step as μ → 0 — clipped to the box; μ follows the gain
// ratio (Nielsen's rule). When the target is reachable this converges
// quadratically to r = 0.
OptimizerSummary minimize_projected_lm(BoxLeastSquares& f, const std::vector<double>& lower,
                                       const std::vector<double>& upper, std::vector<double>& x,
                                       const OptimizerOptions& options);

}  // namespace attain
