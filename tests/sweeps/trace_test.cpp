// Per-iteration traces: every record is the iterate it says it is (its cost and
// projected gradient recomputed there, its step measured from the iterate before),
// a solve's trace ends where the solve does, and keeping a trace changes nothing.
// Then the tasks' traces: a sweep task's solves, an identification start's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/optim/optimizer.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"
#include "sweeps/identification/multistart.hpp"
#include "sweeps/identification/profile.hpp"
#include "sweeps/time_sweep.hpp"

namespace attain {
namespace {

// Rosenbrock in 4 dimensions as residuals r = (10(x_{i+1} − x_i²), 1 − x_i): a
// BoxObjective for the gradient methods and a BoxLeastSquares for LM, one function.
class RosenbrockResiduals final : public BoxObjective, public BoxLeastSquares {
 public:
  static constexpr int n = 4;
  [[nodiscard]] int num_residuals() const override { return 2 * (n - 1); }
  double cost(const double* x) override {
    double r[2 * (n - 1)];
    residuals(x, r, nullptr);
    double J = 0.0;
    for (double v : r) J += 0.5 * v * v;
    return J;
  }
  double residual_jacobian(const double* x, double* r, double* S) override {
    residuals(x, r, S);
    return cost(x);
  }
  double cost_gradient(const double* x, double* g) override {
    double r[2 * (n - 1)], S[2 * (n - 1) * n];
    residuals(x, r, S);
    for (int k = 0; k < n; ++k) {
      g[k] = 0.0;
      for (int i = 0; i < 2 * (n - 1); ++i) g[k] += S[i * n + k] * r[i];
    }
    return cost(x);
  }

 private:
  static void residuals(const double* x, double* r, double* S) {
    if (S != nullptr)
      for (int k = 0; k < 2 * (n - 1) * n; ++k) S[k] = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
      r[2 * i] = 10.0 * (x[i + 1] - x[i] * x[i]);
      r[2 * i + 1] = 1.0 - x[i];
      if (S != nullptr) {
        S[(2 * i) * n + i] = -20.0 * x[i];
        S[(2 * i) * n + i + 1] = 10.0;
        S[(2 * i + 1) * n + i] = -1.0;
      }
    }
  }
};

enum class Method { kLbfgsb, kThesisCg, kProjectedLm };

OptimizerSummary minimise(Method m, RosenbrockResiduals& f, const std::vector<double>& lo,
                          const std::vector<double>& hi, std::vector<double>& x, const OptimizerOptions& o) {
  switch (m) {
    case Method::kLbfgsb:
      return minimize_lbfgsb(f, lo, hi, x, o);
    case Method::kThesisCg:
      return minimize_thesis_cg(f, lo, hi, x, o);
    case Method::kProjectedLm:
      return minimize_projected_lm(f, lo, hi, x, o);
  }
  return {};
}

class EveryOptimizerTrace : public ::testing::TestWithParam<Method> {};

// x_0 ≤ 0.5 holds the minimiser on a bound, so the projection is exercised too.
TEST_P(EveryOptimizerTrace, EachRecordIsTheIterateItNames) {
  RosenbrockResiduals f;
  const std::vector<double> lo(4, -2.0), hi{0.5, 2.0, 2.0, 2.0};
  std::vector<double> x{-1.2, 1.0, -1.2, 1.0};
  OptimizerOptions o;
  o.max_iterations = 5000;
  o.max_evaluations = 100000;
  o.record_iterates = true;
  const OptimizerSummary s = minimise(GetParam(), f, lo, hi, x, o);
  ASSERT_TRUE(is_converged(s.reason)) << to_string(s.reason) << " " << s.message;
  ASSERT_EQ(s.trace.size(), static_cast<std::size_t>(s.iterations) + 1) << "the start and every accepted iterate";
  ASSERT_EQ(s.iterates.size(), s.trace.size() * 4);
  for (std::size_t k = 0; k < s.trace.size(); ++k) {
    const IterationRecord& r = s.trace[k];
    const double* xk = s.iterates.data() + 4 * k;
    EXPECT_EQ(r.iteration, static_cast<int>(k));
    double g[4];
    const double J = f.cost_gradient(xk, g);
    EXPECT_NEAR(r.cost, J, 1e-13 * std::max(1.0, J)) << "record " << k;
    EXPECT_NEAR(r.projected_gradient, projected_gradient_norm(xk, g, lo, hi),
                1e-10 * std::max(1.0, r.projected_gradient))
        << "record " << k;
    if (k == 0) {
      EXPECT_EQ(r.step, 0.0);
      EXPECT_EQ(r.evaluations, 1);
      EXPECT_EQ(r.cost, f.cost(std::vector<double>{-1.2, 1.0, -1.2, 1.0}.data()));
      continue;
    }
    double d2 = 0.0;
    for (int i = 0; i < 4; ++i) d2 += (xk[i] - xk[i - 4]) * (xk[i] - xk[i - 4]);
    EXPECT_NEAR(r.step, std::sqrt(d2), 1e-15 + 1e-12 * r.step) << "record " << k;
    EXPECT_GT(r.step, 0.0);
    EXPECT_LE(r.cost, s.trace[k - 1].cost) << "an accepted iterate does not raise J";
    EXPECT_GT(r.evaluations, s.trace[k - 1].evaluations);
    EXPECT_GE(r.thread_seconds, s.trace[k - 1].thread_seconds);
  }
  EXPECT_EQ(s.trace.back().cost, s.cost) << "the trace ends at the result";
  for (int i = 0; i < 4; ++i) EXPECT_EQ(s.iterates[4 * (s.trace.size() - 1) + i], x[i]);
  EXPECT_LE(s.trace.back().evaluations, s.evaluations());
  EXPECT_NEAR(x[0], 0.5, 1e-6) << "held by its bound";
}

TEST_P(EveryOptimizerTrace, KeepingATraceChangesNothing) {
  RosenbrockResiduals f;
  const std::vector<double> lo(4, -2.0), hi{0.5, 2.0, 2.0, 2.0};
  std::vector<double> x_on{-1.2, 1.0, -1.2, 1.0}, x_off = x_on;
  OptimizerOptions o;
  o.max_iterations = 5000;
  o.max_evaluations = 100000;
  const OptimizerSummary on = minimise(GetParam(), f, lo, hi, x_on, o);
  o.record_trace = false;
  const OptimizerSummary off = minimise(GetParam(), f, lo, hi, x_off, o);
  EXPECT_TRUE(off.trace.empty());
  EXPECT_FALSE(on.trace.empty());
  EXPECT_TRUE(on.iterates.empty()) << "iterates only when asked for";
  EXPECT_EQ(x_on, x_off);  // bit for bit
  EXPECT_EQ(on.cost, off.cost);
  EXPECT_EQ(on.iterations, off.iterations);
  EXPECT_EQ(on.evaluations(), off.evaluations());
  EXPECT_EQ(on.reason, off.reason);
}

std::string method_name(const ::testing::TestParamInfo<Method>& info) {
  switch (info.param) {
    case Method::kLbfgsb:
      return "lbfgsb";
    case Method::kThesisCg:
      return "thesis_cg";
    case Method::kProjectedLm:
      return "projected_lm";
  }
  return "unknown";
}

INSTANTIATE_TEST_SUITE_P(Optimizers, EveryOptimizerTrace,
                         ::testing::Values(Method::kLbfgsb, Method::kThesisCg, Method::kProjectedLm), method_name);

double field(const TaskTrace& t, std::size_t e, TaskTrace::Field f) { return t.at(e, f); }

// Per solve in a task's trace: [first entry, last entry].
std::vector<std::pair<std::size_t, std::size_t>> solves_of(const TaskTrace& t) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t e = 0; e < t.entries(); ++e)
    if (e == 0 || field(t, e, TaskTrace::kSolve) != field(t, e - 1, TaskTrace::kSolve))
      out.emplace_back(e, e);
    else
      out.back().second = e;
  return out;
}

TEST(TaskTrace, ASweepTaskTracesEverySolveItCountsAndEndsAtItsCost) {
  TimeSweepConfig c;
  c.problem.model = ModelRegistry::builtin().create("cylindrical_robot");
  c.problem.x0 = {0.15, 0, 0, 0};
  c.problem.target = {0.15, 0, 1.5707963267948966, 0};
  c.problem.grid = {1.8, 60, 1};
  c.tau_min = 0.6;
  c.tau_max = 1.8;
  c.points = 7;
  c.coarse_intervals = 20;
  c.refine_to = 1e-2;
  c.threads = 2;
  const SweepOutcome o = run_time_sweep(c);
  ASSERT_TRUE(o.reached) << o.message;
  int several = 0;
  for (const TauResult& r : o.tasks) {
    ASSERT_FALSE(r.status.failed()) << r.status.text();
    const TaskTrace& t = r.trace;
    ASSERT_EQ(t.parameters, 0);
    const auto solves = solves_of(t);
    ASSERT_FALSE(solves.empty()) << "task " << r.id;
    several += solves.size() > 1;
    // Each solve's entries are its start and its iterations: the row's iterations are their sum.
    int iterations = 0;
    double least = INFINITY;
    for (std::size_t k = 0; k < solves.size(); ++k) {
      const auto [first, last] = solves[k];
      EXPECT_EQ(field(t, first, TaskTrace::kIteration), 0.0);
      EXPECT_EQ(field(t, last, TaskTrace::kIteration), static_cast<double>(last - first));
      if (k > 0) {
        EXPECT_GT(field(t, first, TaskTrace::kSolve), field(t, first - 1, TaskTrace::kSolve));
        EXPECT_GT(field(t, first, TaskTrace::kEvaluations), field(t, first - 1, TaskTrace::kEvaluations))
            << "evaluations count from the task's first solve";
      }
      iterations += static_cast<int>(last - first);
      least = std::min(least, field(t, last, TaskTrace::kCost));
    }
    EXPECT_EQ(iterations, r.iterations) << "task " << r.id;
    EXPECT_LE(field(t, t.entries() - 1, TaskTrace::kEvaluations), r.evaluations);
    // The kept solution is one solve's end (the polish's, when it improved).
    EXPECT_EQ(least, r.J) << "task " << r.id;
    EXPECT_EQ(field(t, 0, TaskTrace::kEvaluations), 1.0);
  }
  EXPECT_GT(several, 0) << "some task ran more than one starting control";

  TimeSweepConfig untraced = c;
  untraced.solve.optimizer.record_trace = false;
  const SweepOutcome u = run_time_sweep(untraced);
  ASSERT_EQ(u.tasks.size(), o.tasks.size());
  for (std::size_t i = 0; i < u.tasks.size(); ++i) {
    EXPECT_TRUE(u.tasks[i].trace.empty());
    EXPECT_EQ(u.tasks[i].J, o.tasks[i].J) << "the trace changes nothing";
    EXPECT_EQ(u.tasks[i].u, o.tasks[i].u);
  }
  EXPECT_EQ(u.tau_star, o.tau_star);
}

TEST(TaskTrace, AnIdentificationStartTracesItsParametersFromTheStartToTheEstimate) {
  spec::IdentifySpec s = data::read_identify_study(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B.toml",
                                                   ModelRegistry::builtin());
  s.config.starts = 4;
  s.config.threads = 2;
  const int q = static_cast<int>(s.config.problem.estimated.size());
  for (OptimizerMethod method : {OptimizerMethod::kProjectedLm, OptimizerMethod::kLbfgsb}) {
    s.config.method = method;
    const MultiStartOutcome o = run_multistart(s.config);
    for (const StartResult& r : o.starts) {
      ASSERT_FALSE(r.status.failed()) << r.status.text();
      const TaskTrace& t = r.trace;
      ASSERT_EQ(t.parameters, q);
      ASSERT_EQ(t.entries(), static_cast<std::size_t>(r.iterations) + 1);
      const std::size_t last = t.entries() - 1;
      EXPECT_EQ(t.at(0, TaskTrace::kCost), r.cost0);
      EXPECT_EQ(t.at(last, TaskTrace::kCost), r.cost);
      for (int j = 0; j < q; ++j) {
        EXPECT_NEAR(t.at(0, TaskTrace::kFields.size() + j), r.alpha0[j], 1e-12 * std::abs(r.alpha0[j])) << j;
        EXPECT_EQ(t.at(last, TaskTrace::kFields.size() + j), r.alpha[j]) << j;
      }
      EXPECT_LE(t.at(last, TaskTrace::kEvaluations), r.evaluations);
    }
  }
}

}  // namespace
}  // namespace attain
