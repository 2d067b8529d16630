#include "sweeps/campaign/task_trace.hpp"

#include "engine/errors.hpp"

namespace attain {

void TaskTrace::append(int solve, const OptimizerSummary& s, const std::vector<double>& x) {
  const std::size_t p = static_cast<std::size_t>(parameters);
  ATTAIN_ASSERT(x.size() == s.trace.size() * p, "a trace's parameters do not match its records");
  for (std::size_t k = 0; k < s.trace.size(); ++k) {
    const IterationRecord& r = s.trace[k];
    values.insert(values.end(),
                  {static_cast<double>(solve), static_cast<double>(r.iteration), r.cost, r.projected_gradient, r.step,
                   static_cast<double>(evaluations_before_ + r.evaluations), seconds_before_ + r.thread_seconds});
    values.insert(values.end(), x.begin() + static_cast<std::ptrdiff_t>(k * p),
                  x.begin() + static_cast<std::ptrdiff_t>((k + 1) * p));
  }
  evaluations_before_ += s.evaluations();
  seconds_before_ += s.thread_seconds;
}

}  // namespace attain
