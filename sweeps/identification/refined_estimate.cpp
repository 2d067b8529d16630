#include "sweeps/identification/refined_estimate.hpp"

#include <algorithm>
#include <cmath>

#include "engine/validate.hpp"
#include "sweeps/identification/unit_box_objective.hpp"

namespace attain {

namespace {

// J / J0 over the unit box: the optimisers' stopping rules are relative to
// max(|J|, 1), which at the J ~ 1e-15 of a converged noise-free fit stops the solve
// after one step; divided by its starting value, the cost starts at 1 and the rules
// mean "relative to where the refinement began".
class ScaledLeastSquares final : public BoxLeastSquares {
 public:
  ScaledLeastSquares(identification::UnitBoxObjective& f, int q, double J0)
      : f_(f), q_(q), scale_(J0 > 0.0 && std::isfinite(J0) ? 1.0 / J0 : 1.0), root_(std::sqrt(scale_)) {}
  [[nodiscard]] int num_residuals() const override { return f_.num_residuals(); }
  double cost(const double* v) override { return f_.cost(v) * scale_; }
  double residual_jacobian(const double* v, double* r, double* S) override {
    const double J = f_.residual_jacobian(v, r, S);
    const std::size_t R = static_cast<std::size_t>(num_residuals());
    const std::size_t q = static_cast<std::size_t>(q_);
    for (std::size_t i = 0; i < R; ++i) r[i] *= root_;
    for (std::size_t i = 0; i < R * q; ++i) S[i] *= root_;
    return J * scale_;
  }

 private:
  identification::UnitBoxObjective& f_;
  int q_;
  double scale_, root_;
};

}  // namespace

RefinedEstimate refine_best_estimate(const MultiStartConfig& c, const MultiStartOutcome& o) {
  RefinedEstimate out;
  if (o.best_start < 0 || o.starts[o.best_start].alpha.empty()) {
    out.skipped = "no best estimate";
    return out;
  }
  if (!(c.refine_rtol > 0.0)) {
    out.skipped = "refine_rtol = 0";
    return out;
  }
  if (c.refine_rtol >= c.problem.cvodes.rtol) {
    out.skipped = "the fit's rtol " + format_number(c.problem.cvodes.rtol) + " is as tight already";
    return out;
  }
  IdentificationProblemData d = c.problem;
  const double factor = c.refine_rtol / d.cvodes.rtol;
  d.cvodes.rtol = c.refine_rtol;
  d.cvodes.atol *= factor;
  // Tighter steps take more of them: the step limit grows with the tolerance's digits.
  d.cvodes.max_steps = static_cast<long>(std::min(1e9, d.cvodes.max_steps * std::max(1.0, -std::log10(factor))));
  out.rtol = d.cvodes.rtol;
  out.atol = d.cvodes.atol;
  // A Gauss–Newton polish of a converged optimum whatever the starts' method: projected
  // LM converges quadratically there, on the cost relative to its start (above).
  OptimizerOptions options = c.optimizer;
  options.cost_floor = 0.0;
  options.record_trace = false;
  options.record_iterates = false;
  const std::vector<double>& best = o.starts[o.best_start].alpha;
  // Trouble here is the refinement's status; the starts' results stand.
  try {
    const IdentificationProblem problem(d);
    auto integrator = problem.make_workspace();
    identification::UnitBoxObjective f(problem, *integrator);
    std::vector<double> v = f.to_unit(problem.theta_from_alpha(best));
    out.cost_before = f.cost(v.data());
    ScaledLeastSquares scaled(f, problem.num_parameters(), out.cost_before);
    const std::vector<double> lo(v.size(), 0.0), hi(v.size(), 1.0);
    const OptimizerSummary s = minimize_projected_lm(scaled, lo, hi, v, options);
    out.status = f.status_of(s);
    out.iterations = s.iterations;
    out.cost = f.cost(v.data());
    if (!std::isfinite(out.cost)) return out;
    out.alpha = problem.alpha_from_theta(f.theta_at(v.data()));
    out.largest_relative_change = 0.0;
    for (std::size_t j = 0; j < best.size(); ++j)
      out.largest_relative_change =
          std::max(out.largest_relative_change, std::abs(out.alpha[j] - best[j]) / std::max(std::abs(best[j]), 1e-300));
    out.solved = true;
  } catch (const InternalError&) {
    throw;
  } catch (const std::exception& e) {
    out.status = TaskStatus::failure(e.what());
  }
  return out;
}

}  // namespace attain
