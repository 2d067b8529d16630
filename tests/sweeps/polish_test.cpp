// The polish of τ* by switching times (issue #16): the switching-time Jacobian
// against finite differences; polished minimum times against closed forms, to
// 1e-9 and independent of N; a degenerate case the grid gets 0.27 % wrong; a
// singular arc reported, not polished; the certificate's parts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/compiled_model.hpp"
#include "engine/model/autodiff_model.hpp"
#include "io/spec/sweep_spec.hpp"
#include "models/registry.hpp"
#include "sweeps/time_sweep.hpp"
#include "sweeps/time_sweep/polish.hpp"

namespace attain {
namespace {

TimeSweepConfig config(const ModelPtr& model, std::vector<double> x0, std::vector<double> target, double tau_min,
                       double tau_max, int intervals) {
  TimeSweepConfig c;
  c.problem.model = model;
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

TimeSweepConfig config(const std::string& model, std::vector<double> x0, std::vector<double> target, double tau_min,
                       double tau_max, int intervals) {
  return config(ModelRegistry::builtin().create(model), std::move(x0), std::move(target), tau_min, tau_max, intervals);
}

PolishResult sweep_and_polish(const TimeSweepConfig& c) {
  const SweepOutcome o = run_time_sweep(c);
  EXPECT_TRUE(o.reached) << o.message;
  return polish_minimum_time(c, o);
}

// x1' = x2, x2' = u, |u| ≤ 1, to the origin: above the switching curve
// x1 = −x2|x2|/2 the control is −1 then +1, below it +1 then −1.
double double_integrator_minimum_time(double x1, double x2) {
  const double side = x1 + 0.5 * x2 * std::abs(x2);
  if (side > 0.0) return x2 + 2.0 * std::sqrt(x1 + 0.5 * x2 * x2);
  if (side < 0.0) return -x2 + 2.0 * std::sqrt(-x1 + 0.5 * x2 * x2);
  return std::abs(x2);
}

// The oscillator x1' = x2, x2' = −x1 + u from (a, 0), 0 < a < 2: see time_sweep_test.cpp.
double oscillator_minimum_time(double a) {
  const double p1 = (a * a + 2.0 * a) / 4.0;
  const double p2 = -std::sqrt(1.0 - (p1 - 1.0) * (p1 - 1.0));
  return std::atan2(-p2, p1 + 1.0) + std::numbers::pi - std::acos(p1 - 1.0);
}

TEST(SwitchingTimeProblem, JacobianMatchesFiniteDifferences) {
  const ModelPtr robot = ModelRegistry::builtin().create("cylindrical_robot");
  const TerminalProblemData d = [&] {
    TerminalProblemData x;
    x.model = robot;
    x.parameters = robot->info().default_parameters();
    x.x0 = robot->info().example.x0;
    x.target = robot->info().example.target;
    return x;
  }();
  const SwitchingTimeProblem problem(robot.dynamics(), d.parameters, d.x0, d.target, {});
  BangBangControl c;
  c.num_controls = 2;
  c.tau = 1.1;
  // u1: hi → lo at 0.4; u2: lo → hi at 0.3, → lo at 0.9.
  const auto& ctl = robot->info().controls;
  const double l0 = ctl[0].lower, h0 = ctl[0].upper, l1 = ctl[1].lower, h1 = ctl[1].upper;
  c.switch_times = {0.3, 0.4, 0.9};
  c.switch_control = {1, 0, 1};
  c.arc_values = {h0, l1, h0, h1, l0, h1, l0, l1};
  const int n = problem.num_residuals(), K = 3;
  std::vector<double> r(n), jac(n * (K + 1));
  ASSERT_TRUE(problem.residual(c, r.data(), jac.data()).ok);
  for (int k = 0; k <= K; ++k) {
    const double h = 1e-6;
    BangBangControl plus = c, minus = c;
    (k < K ? plus.switch_times[k] : plus.tau) += h;
    (k < K ? minus.switch_times[k] : minus.tau) -= h;
    std::vector<double> rp(n), rm(n);
    ASSERT_TRUE(problem.residual(plus, rp.data(), nullptr).ok);
    ASSERT_TRUE(problem.residual(minus, rm.data(), nullptr).ok);
    for (int i = 0; i < n; ++i) {
      const double fd = (rp[i] - rm[i]) / (2.0 * h);
      EXPECT_NEAR(jac[i * (K + 1) + k], fd, 1e-6 * (1.0 + std::abs(fd))) << "residual " << i << ", unknown " << k;
    }
  }
}

TEST(Polish, DoubleIntegratorFromManyStartsToNineDigits) {
  std::vector<std::pair<double, double>> starts{{1.0, 0.0},  {0.25, 0.0}, {-0.7, 0.3},
                                                {0.4, -1.2}, {2.0, 1.0},  {-1.5, -0.5}};
  // And twenty more, so that τ* takes many values: a last costate sample that missed
  // τ by one rounding (tau * 400 / 400 > tau) once cost the certificate about 7 % of τ's.
  for (int k = 1; k <= 20; ++k) starts.emplace_back(0.13 * k * (k % 2 ? 1.0 : -1.0), -0.6 + 0.07 * k);
  for (auto [a, b] : starts) {
    const double exact = double_integrator_minimum_time(a, b);
    const PolishResult p = sweep_and_polish(config("double_integrator", {a, b}, {0.0, 0.0}, 0.2, 6.0, 50));
    ASSERT_TRUE(p.polished) << "x0 = (" << a << ", " << b << "): " << p.status;
    EXPECT_NEAR(p.tau, exact, 1e-9) << "x0 = (" << a << ", " << b << ")";
    EXPECT_TRUE(p.certificate.certified) << p.certificate.verdict;
    EXPECT_EQ(p.control.num_switches(), 1);
  }
}

TEST(Polish, DoesNotDependOnTheNumberOfIntervals) {
  const PolishResult coarse = sweep_and_polish(config("double_integrator", {-0.7, 0.3}, {0.0, 0.0}, 0.2, 4.0, 50));
  const PolishResult fine = sweep_and_polish(config("double_integrator", {-0.7, 0.3}, {0.0, 0.0}, 0.2, 4.0, 1000));
  ASSERT_TRUE(coarse.polished && fine.polished) << coarse.status << " / " << fine.status;
  EXPECT_NEAR(coarse.tau, fine.tau, 1e-9);
  EXPECT_NEAR(coarse.control.switch_times[0], fine.control.switch_times[0], 1e-9);
  // The grid's own τ* moves with N; the polished one does not.
  EXPECT_GT(std::abs(coarse.grid_tau - coarse.tau), 1e-6);
}

TEST(Polish, HarmonicOscillatorToNineDigits) {
  for (double a : {1.0, 0.5, 1.5}) {
    const PolishResult p = sweep_and_polish(config("harmonic_oscillator", {a, 0.0}, {0.0, 0.0}, 0.5, 5.0, 100));
    ASSERT_TRUE(p.polished) << p.status;
    EXPECT_NEAR(p.tau, oscillator_minimum_time(a), 1e-9) << "a = " << a;
    EXPECT_TRUE(p.certificate.certified) << p.certificate.verdict;
  }
}

// From (2, 0) one arc u = +1 reaches the origin at π; the grid reports 0.27 % less
// (its first interval is free to first order: docs/thesis-comparison.md). The
// polish finds the switch inside that interval moving to t = 0 and drops it.
TEST(Polish, DegenerateOscillatorArcGivesPi) {
  const PolishResult p = sweep_and_polish(config("harmonic_oscillator", {2.0, 0.0}, {0.0, 0.0}, 0.5, 5.0, 200));
  ASSERT_TRUE(p.polished) << p.status;
  EXPECT_NEAR(p.tau, std::numbers::pi, 1e-9);
  EXPECT_EQ(p.control.num_switches(), 0);
  EXPECT_GT(std::abs(p.grid_tau - std::numbers::pi), 1e-3);
  EXPECT_TRUE(p.certificate.certified) << p.certificate.verdict;
  // ψ2 is a half sine vanishing at both ends: no normal multiplier has its signs.
  EXPECT_TRUE(p.certificate.abnormal);
}

// The shipped time-optimal specs against independent direct-collocation values
// extrapolated in N (issue #16: 1.163059, 0.988898, 0.726680, 0.924348, given to
// six decimals).
TEST(Polish, ShippedSpecsAgreeWithCollocationReferences) {
  const std::vector<std::pair<std::string, double>> cases{{"cylindrical_robot", 1.163059},
                                                          {"two_link_arm_a", 0.988898},
                                                          {"two_link_arm_b", 0.726680},
                                                          {"two_link_arm_c", 0.924348}};
  for (const auto& [name, reference] : cases) {
    spec::SweepSpec s =
        spec::read_sweep_spec(std::string(ATTAIN_SOURCE_DIR) + "/specs/" + name + ".toml", ModelRegistry::builtin());
    s.config.threads = 2;
    const PolishResult p = sweep_and_polish(s.config);
    ASSERT_TRUE(p.polished) << name << ": " << p.status;
    EXPECT_NEAR(p.tau, reference, 1e-6) << name;
    EXPECT_TRUE(p.certificate.certified) << name << ": " << p.certificate.verdict;
    EXPECT_FALSE(p.certificate.abnormal) << name;
  }
}

// x' = u1, y' = u2, |u| ≤ 1, from the origin to (1, 0.5): τ* = 1 with u1 = 1, and
// u2 anything with ∫u2 = 0.5, a singular control (its switching function is 0).
struct TwoIntegrators {
  static constexpr int kStates = 2;
  static constexpr int kControls = 2;
  static constexpr int kParameters = 0;
  static constexpr bool kAutonomous = true;
  static ModelInfo info() {
    ModelInfo i;
    i.name = "two_integrators";
    i.states = {{"x", "", ""}, {"y", "", ""}};
    i.controls = {{{"u1", "", ""}, -1.0, 1.0}, {{"u2", "", ""}, -1.0, 1.0}};
    return i;
  }
  template <class T, class P>
  static void rhs(const T& /*t*/, const T* /*x*/, const T* u, const P* /*p*/, T* dx) {
    dx[0] = u[0];
    dx[1] = u[1];
  }
};

TEST(Polish, SingularArcIsReportedNotPolished) {
  const PolishResult p =
      sweep_and_polish(config(make_autodiff_model<TwoIntegrators>(), {0.0, 0.0}, {1.0, 0.5}, 0.2, 2.0, 40));
  EXPECT_FALSE(p.polished);
  EXPECT_NE(p.status.find("skipped"), std::string::npos) << p.status;
  EXPECT_NE(p.status.find("u2"), std::string::npos) << p.status;
  EXPECT_NE(p.status.find("singular"), std::string::npos) << p.status;
}

TEST(Polish, UnreachedTargetIsSkipped) {
  TimeSweepConfig c = config("double_integrator", {1.0, 0.0}, {0.0, 0.0}, 0.2, 1.0, 30);
  const SweepOutcome o = run_time_sweep(c);
  ASSERT_FALSE(o.reached);
  const PolishResult p = polish_minimum_time(c, o);
  EXPECT_FALSE(p.polished);
  EXPECT_NE(p.status.find("not reached"), std::string::npos) << p.status;
}

TEST(Polish, StructureFromTheGridEstimatesSwitchesInsideTheirInterval) {
  const ModelInfo info = ModelRegistry::builtin().create("double_integrator")->info();
  // 10 intervals of 0.1: −1 on three, a third of the fourth at −1, +1 after.
  std::vector<double> u(10, 1.0);
  u[0] = u[1] = u[2] = -1.0;
  u[3] = 1.0 / 3.0;  // 1/3·(−1) + 2/3·(+1)
  const BangBangGuess g = bang_bang_structure(u, 10, 1.0, {-1.0}, {1.0}, info);
  ASSERT_TRUE(g.ok) << g.reason;
  ASSERT_EQ(g.control.num_switches(), 1);
  EXPECT_NEAR(g.control.switch_times[0], 0.3 + 0.1 / 3.0, 1e-12);
  EXPECT_EQ(g.control.arc(0)[0], -1.0);
  EXPECT_EQ(g.control.arc(1)[0], 1.0);
  // Three intervals between the bounds, between −1 and +1: an interior arc, not a switch.
  std::vector<double> w(10, 1.0);
  w[0] = w[1] = w[2] = -1.0;
  w[3] = w[4] = w[5] = 0.1;
  const BangBangGuess interior = bang_bang_structure(w, 10, 1.0, {-1.0}, {1.0}, info);
  EXPECT_FALSE(interior.ok);
  EXPECT_NE(interior.reason.find("control u is between its bounds from t = 0.3 to 0.6"), std::string::npos)
      << interior.reason;
}

}  // namespace
}  // namespace attain
