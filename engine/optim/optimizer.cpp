#include "engine/optim/optimizer.hpp"

#include <algorithm>
#include <cmath>

#include "engine/thread_clock.hpp"

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::kCostChange:
      return "cost_change";
    case StopReason::kProjectedGradient:
      return "projected_gradient";
    case StopReason::kCostFloor:
      return "cost_floor";
    case StopReason::kIterationLimit:
      return "iteration_limit";
    case StopReason::kEvaluationLimit:
      return "evaluation_limit";
    case StopReason::kLineSearchFailure:
      return "line_search_failure";
    case StopReason::kNumericalFailure:
      return "numerical_failure";
  }
  return "unknown";
}

bool is_converged(StopReason r) {
  return r == StopReason::kCostChange || r == StopReason::kProjectedGradient || r == StopReason::kCostFloor;
}

void OptimizerOptions::validate(const std::string& table) const {
  auto at_least_one = [&](int v, const char* key) {
    if (v < 1) throw InputError(table + "." + key, std::to_string(v) + " must be at least 1");
  };
  auto non_negative = [&](double v, const char* key) {
    if (!std::isfinite(v) || v < 0.0)
      throw InputError(table + "." + key, format_number(v) + " must be a non-negative number");
  };
  at_least_one(max_iterations, "max_iterations");
  at_least_one(max_evaluations, "max_evaluations");
  at_least_one(lbfgs_memory, "lbfgs_memory");
  non_negative(cost_change_tolerance, "cost_change_tolerance");
  non_negative(projected_gradient_tolerance, "projected_gradient_tolerance");
  non_negative(cost_floor, "cost_floor");
}

double projected_gradient_norm(const double* x, const double* g, const std::vector<double>& lower,
                               const std::vector<double>& upper) {
  double inf = 0.0;
  for (std::size_t i = 0; i < lower.size(); ++i) {
    if ((x[i] <= lower[i] && g[i] > 0.0) || (x[i] >= upper[i] && g[i] < 0.0)) continue;
    inf = std::max(inf, std::abs(g[i]));
  }
  return inf;
}

IterationTracer::IterationTracer(const OptimizerOptions& options, std::size_t n)
    : on_(options.record_trace), iterates_(options.record_trace && options.record_iterates), n_(n) {
  if (on_) t0_ = thread_cpu_seconds();
}

void IterationTracer::record(OptimizerSummary& s, double J, double pg, const double* x) {
  if (!on_) return;
  IterationRecord r;
  r.iteration = s.iterations;
  r.cost = J;
  r.projected_gradient = pg;
  if (!last_.empty()) {
    double d2 = 0.0;
    for (std::size_t i = 0; i < n_; ++i) d2 += (x[i] - last_[i]) * (x[i] - last_[i]);
    r.step = std::sqrt(d2);
  }
  r.evaluations = s.evaluations();
  r.thread_seconds = thread_cpu_seconds() - t0_;
  s.trace.push_back(r);
  last_.assign(x, x + n_);
  if (iterates_) s.iterates.insert(s.iterates.end(), x, x + n_);
}

void IterationTracer::finish(OptimizerSummary& s) const {
  if (on_) s.thread_seconds = thread_cpu_seconds() - t0_;
}

bool stop_at_floor_or_limit(double J, const OptimizerOptions& options, OptimizerSummary& summary) {
  if (J <= options.cost_floor)
    summary.reason = StopReason::kCostFloor;
  else if (summary.iterations >= options.max_iterations)
    summary.reason = StopReason::kIterationLimit;
  else if (summary.evaluations() >= options.max_evaluations)
    summary.reason = StopReason::kEvaluationLimit;
  else
    return false;
  return true;
}

}  // namespace attain
