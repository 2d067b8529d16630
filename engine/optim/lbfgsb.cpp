// Adapter for the reference L-BFGS-B 3.0 Fortran code (Debian's liblbfgsb-dev,
// which ships no header). setulb_ keeps all of its state in the arrays passed
// to it, so concurrent solves on different threads are independent.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/optim/optimizer.hpp"

extern "C" void setulb_(const int* n, const int* m, double* x, const double* l, const double* u, const int* nbd,
                        double* f, double* g, const double* factr, const double* pgtol, double* wa, int* iwa,
                        char* task, const int* iprint, char* csave, int* lsave, int* isave, double* dsave,
                        std::size_t task_len, std::size_t csave_len);

namespace attain {

namespace {

constexpr std::size_t kTaskLength = 60;

bool task_is(const char* task, const char* prefix) { return std::strncmp(task, prefix, std::strlen(prefix)) == 0; }

void set_task(char* task, const char* text) {
  std::memset(task, ' ', kTaskLength);
  std::memcpy(task, text, std::strlen(text));
}

std::string task_text(const char* task) {
  std::string s(task, kTaskLength);
  s.erase(s.find_last_not_of(' ') + 1);
  return s;
}

}  // namespace

OptimizerSummary minimize_lbfgsb(BoxObjective& objective, const std::vector<double>& lower,
                                 const std::vector<double>& upper, std::vector<double>& x,
                                 const OptimizerOptions& options) {
  const int n = static_cast<int>(x.size());
  const int m = options.lbfgs_memory;
  std::vector<int> nbd(n, 2);  // 2: both bounds
  std::vector<double> g(n);
  std::vector<double> wa(static_cast<std::size_t>(2 * m * n + 5 * n + 11 * m * m + 8 * m));
  std::vector<int> iwa(3 * static_cast<std::size_t>(n));
  char task[kTaskLength], csave[kTaskLength];
  int lsave[4] = {0, 0, 0, 0};
  int isave[44] = {};
  double dsave[29] = {};
  const int iprint = -1;
  // factr is in units of machine epsilon: L-BFGS-B stops when the relative
  // reduction of f is below factr·eps.
  const double factr = options.cost_change_tolerance / std::numeric_limits<double>::epsilon();
  const double pgtol = options.projected_gradient_tolerance;
  for (int i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);

  OptimizerSummary summary;
  std::vector<double> best_x = x;
  double best_f = std::numeric_limits<double>::infinity();
  double f = 0.0;
  IterationTracer tracer(options, static_cast<std::size_t>(n));
  auto trace_iterate = [&] {
    if (tracer.on()) tracer.record(summary, f, projected_gradient_norm(x.data(), g.data(), lower, upper), x.data());
  };
  set_task(task, "START");
  for (;;) {
    setulb_(&n, &m, x.data(), lower.data(), upper.data(), nbd.data(), &f, g.data(), &factr, &pgtol, wa.data(),
            iwa.data(), task, &iprint, csave, lsave, isave, dsave, kTaskLength, kTaskLength);
    if (task_is(task, "FG")) {
      if (summary.evaluations() >= options.max_evaluations) {
        summary.reason = StopReason::kEvaluationLimit;
        break;
      }
      f = objective.cost_gradient(x.data(), g.data());
      ++summary.gradient_evaluations;
      if (!std::isfinite(f)) {
        // L-BFGS-B cannot step around an infeasible point: stop with the best iterate.
        summary.reason = summary.iterations == 0 && !std::isfinite(best_f) ? StopReason::kNumericalFailure
                                                                           : StopReason::kLineSearchFailure;
        summary.message = "the model's integration blew up at a trial point";
        break;
      }
      if (!std::isfinite(best_f)) {  // the starting point
        best_f = f;
        best_x = x;
        trace_iterate();
        if (f <= options.cost_floor) {
          summary.reason = StopReason::kCostFloor;
          break;
        }
      }
    } else if (task_is(task, "NEW_X")) {
      ++summary.iterations;
      best_f = f;
      best_x = x;
      trace_iterate();
      if (f <= options.cost_floor) {
        summary.reason = StopReason::kCostFloor;
        break;
      }
      if (summary.iterations >= options.max_iterations) {
        summary.reason = StopReason::kIterationLimit;
        break;
      }
    } else if (task_is(task, "CONV")) {
      summary.message = task_text(task);
      summary.reason =
          summary.message.find("PROJ") != std::string::npos ? StopReason::kProjectedGradient : StopReason::kCostChange;
      if (f < best_f) {
        best_f = f;
        best_x = x;
      }
      break;
    } else if (task_is(task, "ABNO") || task_is(task, "WARN")) {
      summary.message = task_text(task);
      summary.reason = StopReason::kLineSearchFailure;
      break;
    } else {  // "ERROR: ..." means the arguments were wrong: a bug here, not user input.
      summary.message = task_text(task);
      summary.reason = StopReason::kNumericalFailure;
      break;
    }
  }
  tracer.finish(summary);
  x = best_x;
  summary.cost = best_f;
  return summary;
}

}  // namespace attain
