#include "engine/optim/optimizer.hpp"

namespace attain {

std::string_view to_string(StopReason r) {
  switch (r) {
    case StopReason::kCostChange: return "cost_change";
    case StopReason::kProjectedGradient: return "projected_gradient";
    case StopReason::kCostFloor: return "cost_floor";
    case StopReason::kIterationLimit: return "iteration_limit";
    case StopReason::kEvaluationLimit: return "evaluation_limit";
    case StopReason::kLineSearchFailure: return "line_search_failure";
    case StopReason::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

bool is_converged(StopReason r) {
  return r == StopReason::kCostChange || r == StopReason::kProjectedGradient ||
         r == StopReason::kCostFloor;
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
