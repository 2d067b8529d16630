// Both optimisers on problems with known minimisers, inside and on the bounds.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/optim/optimizer.hpp"

namespace attain {
namespace {

// Rosenbrock in n dimensions; with the box [-2, 0.5] the minimiser has x_0 on its
// upper bound. Unconstrained minimum at (1, …, 1).
class Rosenbrock final : public BoxObjective {
 public:
  double cost(const double* x) override {
    double f = 0.0;
    for (int i = 0; i + 1 < n; ++i) f += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
    return f;
  }
  double cost_gradient(const double* x, double* g) override {
    for (int i = 0; i < n; ++i) g[i] = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
      const double r = x[i + 1] - x[i] * x[i];
      g[i] += -400.0 * r * x[i] - 2.0 * (1.0 - x[i]);
      g[i + 1] += 200.0 * r;
    }
    return cost(x);
  }
  int n = 4;
};

// ½ Σ (x_i − c_i)² with c outside the box for some i: the minimiser is clip(c).
class ShiftedQuadratic final : public BoxObjective {
 public:
  double cost(const double* x) override {
    double f = 0.0;
    for (int i = 0; i < 5; ++i) f += 0.5 * (i + 1) * std::pow(x[i] - c[i], 2);
    return f;
  }
  double cost_gradient(const double* x, double* g) override {
    for (int i = 0; i < 5; ++i) g[i] = (i + 1) * (x[i] - c[i]);
    return cost(x);
  }
  double c[5] = {0.3, -2.0, 2.0, 0.0, -0.7};
};

using Minimizer = OptimizerSummary (*)(BoxObjective&, const std::vector<double>&, const std::vector<double>&,
                                       std::vector<double>&, const OptimizerOptions&);

class EveryOptimizer : public ::testing::TestWithParam<Minimizer> {};

TEST_P(EveryOptimizer, FindsTheUnconstrainedRosenbrockMinimum) {
  Rosenbrock f;
  std::vector<double> x{-1.2, 1.0, -1.2, 1.0};
  OptimizerOptions o;
  o.max_iterations = 20000;
  o.max_evaluations = 400000;
  const auto s = GetParam()(f, std::vector<double>(4, -5.0), std::vector<double>(4, 5.0), x, o);
  EXPECT_TRUE(is_converged(s.reason)) << to_string(s.reason) << " " << s.message;
  for (double v : x) EXPECT_NEAR(v, 1.0, 1e-4);
  EXPECT_LT(s.cost, 1e-8);
}

TEST_P(EveryOptimizer, StopsOnTheBoundsWhereTheMinimiserIsClipped) {
  ShiftedQuadratic f;
  std::vector<double> x(5, 0.9);
  OptimizerOptions o;
  const auto s = GetParam()(f, std::vector<double>(5, -1.0), std::vector<double>(5, 1.0), x, o);
  EXPECT_TRUE(is_converged(s.reason)) << to_string(s.reason);
  const double expected[5] = {0.3, -1.0, 1.0, 0.0, -0.7};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(x[i], expected[i], 1e-6) << i;
}

TEST_P(EveryOptimizer, StopsAtTheCostFloor) {
  ShiftedQuadratic f;
  std::vector<double> x(5, 0.9);
  OptimizerOptions o;
  o.cost_floor = 2.0;  // the minimum is 0.5·2·1 + 0.5·3·1 = 2.5 > 2: never reached …
  auto s = GetParam()(f, std::vector<double>(5, -1.0), std::vector<double>(5, 1.0), x, o);
  EXPECT_NE(s.reason, StopReason::kCostFloor);
  o.cost_floor = 3.0;  // … this one is.
  x.assign(5, 0.9);
  s = GetParam()(f, std::vector<double>(5, -1.0), std::vector<double>(5, 1.0), x, o);
  EXPECT_EQ(s.reason, StopReason::kCostFloor);
  EXPECT_LE(s.cost, 3.0);
}

TEST_P(EveryOptimizer, ReportsANonFiniteStartAsNumericalFailure) {
  class Inf final : public BoxObjective {
   public:
    double cost(const double*) override { return INFINITY; }
    double cost_gradient(const double*, double*) override { return INFINITY; }
  } f;
  std::vector<double> x(2, 0.0);
  const auto s = GetParam()(f, {-1, -1}, {1, 1}, x, OptimizerOptions{});
  EXPECT_EQ(s.reason, StopReason::kNumericalFailure);
}

// Along −g from x = 0 this cost rises to a ripple's crest at 0.005 and falls to
// a trough at 0.01 that is still above J(0); only steps below 2e-4 lower it. The
// CG's first trials are 0.01 and 0.02 (1 % of the gradient, doubled), so a line
// search that stops at the first rise (J(0.005) > J(0.01)) stops with nothing
// lower than J(0) and reports failure from a point that is not a minimum.
TEST(ThesisCg, HalvesOnPastARiseThatLowersNothing) {
  class Ripple final : public BoxObjective {
   public:
    double cost(const double* x) override {
      const double v = x[0];
      return (v - 1.0) * (v - 1.0) + 300.0 * v * v + 0.05 * (1.0 - std::cos(2.0 * M_PI * v / 0.01));
    }
    double cost_gradient(const double* x, double* g) override {
      const double v = x[0];
      g[0] = 2.0 * (v - 1.0) + 600.0 * v + 0.05 * (2.0 * M_PI / 0.01) * std::sin(2.0 * M_PI * v / 0.01);
      return cost(x);
    }
  } f;
  std::vector<double> x{0.0};
  const double start = f.cost(x.data());
  ASSERT_GT(f.cost(std::vector<double>{0.01}.data()), start);  // the trough is above J(0)
  ASSERT_GT(f.cost(std::vector<double>{0.005}.data()), f.cost(std::vector<double>{0.01}.data()));
  const auto s = minimize_thesis_cg(f, {-1.0}, {1.0}, x, OptimizerOptions{});
  EXPECT_TRUE(is_converged(s.reason)) << to_string(s.reason) << " " << s.message;
  EXPECT_LT(s.cost, start - 5e-5);
  std::vector<double> g(1);
  f.cost_gradient(x.data(), g.data());
  EXPECT_LT(std::abs(g[0]), 1e-4) << "x = " << x[0];
}

// A gradient of the wrong sign: no step along −g lowers J, and that is a failure to
// report, not the round-off convergence of a search that found nothing to lower.
TEST(ThesisCg, AGradientNoStepFollowsIsALineSearchFailure) {
  class Wrong final : public BoxObjective {
   public:
    double cost(const double* x) override { return (x[0] - 0.5) * (x[0] - 0.5); }
    double cost_gradient(const double* x, double* g) override {
      g[0] = -2.0 * (x[0] - 0.5);  // the sign turned
      return cost(x);
    }
  } f;
  std::vector<double> x{0.0};
  const auto s = minimize_thesis_cg(f, {-1.0}, {1.0}, x, OptimizerOptions{});
  EXPECT_EQ(s.reason, StopReason::kLineSearchFailure) << to_string(s.reason);
  EXPECT_FALSE(is_converged(s.reason));
}

// An ill-conditioned valley (curvatures 1 … 1e4) that is not quadratic: steepest
// descent needs tens of thousands of iterations, conjugate directions restarted
// every n iterations a few dozen. Catches a CG that restarts at every iteration
// once it has restarted once (the restart counter must start again at 0).
TEST(ThesisCg, KeepsConjugateDirectionsAfterItsRestarts) {
  class Valley final : public BoxObjective {
   public:
    double cost(const double* x) override {
      double q = 0.0, r2 = 0.0;
      for (int i = 0; i < 6; ++i) {
        q += 0.5 * std::pow(10.0, 0.8 * i) * (x[i] - 1.0) * (x[i] - 1.0);
        r2 += (x[i] - 1.0) * (x[i] - 1.0);
      }
      return q + 0.25 * r2 * r2;
    }
    double cost_gradient(const double* x, double* g) override {
      double r2 = 0.0;
      for (int i = 0; i < 6; ++i) r2 += (x[i] - 1.0) * (x[i] - 1.0);
      for (int i = 0; i < 6; ++i) g[i] = (std::pow(10.0, 0.8 * i) + r2) * (x[i] - 1.0);
      return cost(x);
    }
  } f;
  std::vector<double> x(6, 0.0);
  OptimizerOptions o;
  o.max_iterations = 2000;
  const auto s = minimize_thesis_cg(f, std::vector<double>(6, -5.0), std::vector<double>(6, 5.0), x, o);
  EXPECT_TRUE(is_converged(s.reason)) << to_string(s.reason) << " " << s.message;
  EXPECT_LT(s.iterations, 200);
  for (double v : x) EXPECT_NEAR(v, 1.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Optimizers, EveryOptimizer, ::testing::Values(&minimize_lbfgsb, &minimize_thesis_cg),
                         [](const auto& info) { return info.index == 0 ? "lbfgsb" : "thesis_cg"; });

}  // namespace
}  // namespace attain

namespace attain {
namespace {

// r(x) = A x − b with 2 residuals and 4 variables in [-1, 1]^4.
class LinearResiduals final : public BoxLeastSquares {
 public:
  explicit LinearResiduals(std::vector<double> b) : b_(std::move(b)) {}
  [[nodiscard]] int num_residuals() const override { return 2; }
  double cost(const double* x) override {
    double r[2];
    eval(x, r);
    return 0.5 * (r[0] * r[0] + r[1] * r[1]);
  }
  double residual_jacobian(const double* x, double* r, double* S) override {
    eval(x, r);
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < 4; ++k) S[i * 4 + k] = A[i][k];
    return 0.5 * (r[0] * r[0] + r[1] * r[1]);
  }

 private:
  void eval(const double* x, double* r) const {
    for (int i = 0; i < 2; ++i) {
      r[i] = -b_[i];
      for (int k = 0; k < 4; ++k) r[i] += A[i][k] * x[k];
    }
  }
  static constexpr double A[2][4] = {{1, 1, 0, 0}, {0, 0, 1, 1}};
  std::vector<double> b_;
};

TEST(ProjectedLm, ReachesAReachableTargetExactly) {
  LinearResiduals f({1.0, -0.5});  // x0 + x1 = 1, x2 + x3 = -0.5: feasible
  std::vector<double> x(4, 0.9);
  OptimizerOptions o;
  o.cost_floor = 1e-20;
  const auto s = minimize_projected_lm(f, std::vector<double>(4, -1.0), std::vector<double>(4, 1.0), x, o);
  EXPECT_TRUE(is_converged(s.reason)) << to_string(s.reason);
  EXPECT_LT(s.cost, 1e-20);
  EXPECT_NEAR(x[0] + x[1], 1.0, 1e-10);
  EXPECT_NEAR(x[2] + x[3], -0.5, 1e-10);
  EXPECT_LT(s.iterations, 10);  // Gauss–Newton on a linear problem
}

TEST(ProjectedLm, PutsAVariableOnItsBoundAndSolvesForTheRestInTheSameStep) {
  // x0 + x1 = 1.9 from x0 = 0.95: the least-norm step would take x0 to 1.425; x0
  // goes onto its bound 1 and x1 takes the rest (0.9, less the damping's share),
  // so one step nearly reaches it. Clipping the step alone would leave x0 + x1 = 1.475.
  LinearResiduals f({1.9, 0.0});
  std::vector<double> x{0.95, 0.0, 0.0, 0.0};
  OptimizerOptions o;
  o.max_iterations = 1;
  const auto s = minimize_projected_lm(f, std::vector<double>(4, -1.0), std::vector<double>(4, 1.0), x, o);
  EXPECT_EQ(s.iterations, 1);
  EXPECT_EQ(x[0], 1.0);
  EXPECT_NEAR(x[0] + x[1], 1.9, 1e-2);
}

TEST(ProjectedLm, StopsOnTheBoundsWhenTheTargetIsOutOfReach) {
  LinearResiduals f({3.0, 0.0});  // x0 + x1 ≤ 2 < 3: the nearest point has x0 = x1 = 1
  std::vector<double> x{0.0, -0.5, 0.3, 0.3};
  OptimizerOptions o;
  const auto s = minimize_projected_lm(f, std::vector<double>(4, -1.0), std::vector<double>(4, 1.0), x, o);
  EXPECT_TRUE(is_converged(s.reason)) << to_string(s.reason);
  EXPECT_NEAR(x[0], 1.0, 1e-12);
  EXPECT_NEAR(x[1], 1.0, 1e-12);
  EXPECT_NEAR(x[2] + x[3], 0.0, 1e-8);
  EXPECT_NEAR(s.cost, 0.5, 1e-10);
}

}  // namespace
}  // namespace attain
