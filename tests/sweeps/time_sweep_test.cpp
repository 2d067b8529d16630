// The sweep against problems whose minimum times are known in closed form, the
// not-reached case, numerical failure in one task, and thread-count independence.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "engine/errors.hpp"
#include "engine/compiled_model.hpp"
#include "models/registry.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"
#include "sweeps/time_sweep.hpp"
#include "support/trace_checks.hpp"

namespace attain {
namespace {

TimeSweepConfig config(const std::string& model, std::vector<double> x0, std::vector<double> target, double tau_min,
                       double tau_max, int intervals) {
  TimeSweepConfig c;
  c.problem.model = ModelRegistry::builtin().create(model);
  c.problem.x0 = std::move(x0);
  c.problem.target = std::move(target);
  c.problem.grid = {tau_max, intervals, 1};
  c.tau_min = tau_min;
  c.tau_max = tau_max;
  c.points = 16;
  c.phi_tolerance = 1e-5;
  c.refine_to = 1e-4;
  c.threads = 2;
  return c;
}

// Oscillator x1' = x2, x2' = -x1 + u, |u| ≤ 1, from (a, 0) with 0 < a < 2 to the
// origin: u = -1 on the circle about (-1, 0) until it meets the final arc (the
// circle of radius 1 about (1, 0)), then u = +1. Both arcs are run clockwise at
// unit angular speed, so τ* is the sum of the two angles.
double oscillator_minimum_time(double a) {
  const double p1 = (a * a + 2.0 * a) / 4.0;  // where the circles meet
  const double p2 = -std::sqrt(1.0 - (p1 - 1.0) * (p1 - 1.0));
  return std::atan2(-p2, p1 + 1.0) + std::numbers::pi - std::acos(p1 - 1.0);
}

TEST(TimeSweep, DoubleIntegratorMinimumTimeIsTwoSqrtOfTheDistance) {
  for (double x10 : {1.0, 0.25}) {
    const double tau_star = 2.0 * std::sqrt(x10);
    const int N = 100;
    TimeSweepConfig c = config("double_integrator", {x10, 0.0}, {0.0, 0.0}, 0.2, 4.0, N);
    const SweepOutcome o = run_time_sweep(c);
    ASSERT_TRUE(o.reached) << o.message;
    // Error budget: the refinement width plus the O(τ/N) of piecewise-constant controls.
    EXPECT_NEAR(o.tau_star, tau_star, c.refine_to + tau_star / N) << o.message;
    EXPECT_LE(o.bracket_hi - o.bracket_lo, c.refine_to);
    const TauResult& best = o.tasks[o.optimal_task];
    EXPECT_TRUE(best.reached);
    TerminalProblemData d = c.problem;
    d.grid.tau = best.tau;
    const OptimalTrajectory opt = compute_optimal_trajectory(TerminalProblem(d), best.u);
    ASSERT_EQ(opt.switching_times[0].size(), 1u);
    EXPECT_NEAR(opt.switching_times[0][0], tau_star / 2.0, 2.0 * tau_star / N);
    // Just above the discrete τ*, slack lets a few intervals leave the bounds.
    EXPECT_GT(opt.bang_fraction[0], 0.8);
  }
}

TEST(TimeSweep, HarmonicOscillatorMinimumTimeMatchesTheSynthesis) {
  for (double a : {1.0, 0.5}) {
    const double tau_star = oscillator_minimum_time(a);
    const int N = 200;
    TimeSweepConfig c = config("harmonic_oscillator", {a, 0.0}, {0.0, 0.0}, 0.5, 5.0, N);
    const SweepOutcome o = run_time_sweep(c);
    ASSERT_TRUE(o.reached) << o.message;
    EXPECT_NEAR(o.tau_star, tau_star, c.refine_to + tau_star / N) << "a = " << a;
  }
  EXPECT_NEAR(oscillator_minimum_time(1.0), 1.8234765819369751, 1e-12);
}

TEST(TimeSweep, ThesisStrategyCgAndLmFindTheSameMinimumTime) {
  TimeSweepConfig c = config("double_integrator", {1.0, 0.0}, {0.0, 0.0}, 0.5, 4.0, 60);
  c.strategy = SweepStrategy::kThesis;
  const SweepOutcome thesis = run_time_sweep(c);
  ASSERT_TRUE(thesis.reached) << thesis.message;
  EXPECT_NEAR(thesis.tau_star, 2.0, c.refine_to + 2.0 / 60);
  c.strategy = SweepStrategy::kGrid;
  c.solve.method = OptimizerMethod::kThesisCg;
  const SweepOutcome cg = run_time_sweep(c);
  ASSERT_TRUE(cg.reached) << cg.message;
  EXPECT_NEAR(cg.tau_star, 2.0, c.refine_to + 2.0 / 60);
  c.solve.method = OptimizerMethod::kProjectedLm;
  const SweepOutcome lm = run_time_sweep(c);
  ASSERT_TRUE(lm.reached) << lm.message;
  EXPECT_NEAR(lm.tau_star, 2.0, c.refine_to + 2.0 / 60);
}

TEST(TimeSweep, AStopRequestEndsTheRunWithRunStopped) {
  TimeSweepConfig c = config("double_integrator", {1.0, 0.0}, {0.0, 0.0}, 0.2, 4.0, 100);
  const int all = static_cast<int>(run_time_sweep(c).tasks.size());
  std::atomic<int> seen{0};
  const TaskSink count = [&seen](const TauResult&) { ++seen; };
  EXPECT_THROW(run_time_sweep(c, count, nullptr, [&seen] { return seen.load() >= 3; }), RunStopped);
  EXPECT_GE(seen.load(), 3);
  EXPECT_LT(seen.load(), all);
}

TEST(TimeSweep, UnreachableTargetReportsTheNearestApproach) {
  // No control (bounds [0, 0]): x(t) = (cos t, -sin t) from (1, 0), so the distance
  // to (-2, 0) is φ(τ) = √(5 + 4 cos τ): m0 = 1 at τ0 = π.
  TimeSweepConfig c = config("harmonic_oscillator", {1.0, 0.0}, {-2.0, 0.0}, 1.0, 5.0, 100);
  c.problem.lower = {0.0};
  c.problem.upper = {0.0};
  c.refine_to = 1e-3;
  const SweepOutcome o = run_time_sweep(c);
  EXPECT_FALSE(o.reached);
  EXPECT_TRUE(std::isnan(o.tau_star));
  EXPECT_NEAR(o.phi_min, 1.0, 1e-6);  // φ(π + δ) = 1 + O(δ²), δ ≤ refine_to
  EXPECT_NEAR(o.tau_at_phi_min, std::numbers::pi, 2e-3);
  EXPECT_NE(o.message.find("not reached"), std::string::npos) << o.message;
  ASSERT_GE(o.optimal_task, 0);
  EXPECT_EQ(o.tasks[o.optimal_task].tau, o.tau_at_phi_min);
}

// x' = x² + u blows up in finite time: from x0 = 1 with |u| ≤ 0.1, before t = 1/0.9.
struct Riccati {
  static constexpr int kStates = 1, kControls = 1, kParameters = 0;
  static constexpr bool kAutonomous = true;
  static ModelInfo info() {
    ModelInfo i;
    i.name = "riccati";
    i.states = {{"x", "1", ""}};
    i.controls = {{{"u", "1", ""}, -0.1, 0.1}};
    return i;
  }
  template <class T, class P>
  static void rhs(const T&, const T* x, const T* u, const P*, T* dx) {
    dx[0] = x[0] * x[0] + u[0];
  }
};

TEST(TimeSweep, ABlowUpIsATaskStatusAndTheSweepGoesOn) {
  TimeSweepConfig c;
  c.problem.model = make_autodiff_model<Riccati>();
  c.problem.x0 = {1.0};
  c.problem.target = {0.0};
  c.problem.grid = {3.0, 50, 1};
  c.tau_min = 0.1;
  c.tau_max = 3.0;
  c.points = 8;
  c.threads = 2;
  const SweepOutcome o = run_time_sweep(c);
  int failed = 0, ok = 0;
  for (const auto& r : o.tasks) {
    if (r.status.failed()) {
      ++failed;
      EXPECT_EQ(r.status.kind, TaskKind::kFailed);
      EXPECT_EQ(r.status.text().rfind("failed:", 0), 0u) << r.status.text();
      EXPECT_GT(r.tau, 1.0);  // only past the blow-up time
    } else {
      ++ok;
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(ok, 0);
  EXPECT_FALSE(o.reached);
  EXPECT_TRUE(std::isfinite(o.phi_min));
}

TEST(TimeSweep, ResultsDoNotDependOnTheThreadCount) {
  TimeSweepConfig c = config("cylindrical_robot", {0.15, 0, 0, 0}, {0.15, 0, std::numbers::pi / 2, 0}, 0.6, 1.8, 60);
  c.coarse_intervals = 20;
  c.points = 9;
  c.refine_to = 1e-3;
  c.threads = 1;
  const SweepOutcome one = run_time_sweep(c);
  c.threads = 2;
  const SweepOutcome two = run_time_sweep(c);
  ASSERT_EQ(one.tasks.size(), two.tasks.size());
  for (std::size_t i = 0; i < one.tasks.size(); ++i) {
    EXPECT_EQ(one.tasks[i].tau, two.tasks[i].tau) << i;
    EXPECT_EQ(one.tasks[i].J, two.tasks[i].J) << i;  // bit for bit
    EXPECT_EQ(one.tasks[i].u, two.tasks[i].u) << i;
    EXPECT_EQ(one.tasks[i].best_start, two.tasks[i].best_start) << i;
    testing::expect_same_trace(one.tasks[i].trace, two.tasks[i].trace, "task " + std::to_string(i));
  }
  EXPECT_EQ(one.tau_star, two.tau_star);
  EXPECT_TRUE(one.reached);
}

TEST(TimeSweepConfig, RejectsBadValuesNamingTheKey) {
  TimeSweepConfig c = config("double_integrator", {1.0, 0.0}, {0.0, 0.0}, 2.0, 1.0, 10);
  EXPECT_THROW(
      {
        try {
          c.validate();
        } catch (const std::exception& e) {
          EXPECT_NE(std::string(e.what()).find("sweep.tau_min: 2 must be below tau_max = 1"), std::string::npos)
              << e.what();
          throw;
        }
      },
      std::exception);
  c = config("double_integrator", {1.0, 0.0}, {0.0, 0.0}, 0.5, 1.0, 10);
  c.points = 1;
  EXPECT_THROW(c.validate(), std::exception);
  c.points = 5;
  c.grid_starts = {"zeros"};
  EXPECT_THROW(c.validate(), std::exception);
}

}  // namespace
}  // namespace attain
