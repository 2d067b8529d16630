// RK4 and its discrete adjoint: order of accuracy against closed-form solutions,
// and the adjoint gradient against central finite differences for every model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/integrators/rk4.hpp"
#include "engine/problems/terminal_problem.hpp"
#include "models/registry.hpp"
#include "engine/compiled_model.hpp"
#include "support/finite_difference.hpp"
#include "support/forced_pendulum.hpp"

namespace attain {
namespace {

// x1' = x2, x2' = -x1 + u with constant u: x1 = u + (x10 - u) cos t + x20 sin t.
double oscillator_error(int steps) {
  const ModelPtr m = ModelRegistry::builtin().create("harmonic_oscillator");
  const double u = 0.5, x10 = 1.0, x20 = -0.3, tau = 2.0;
  const std::vector<double> x0{x10, x20}, p{1.0};
  const TimeGrid grid{tau, 1, steps};
  const std::vector<double> controls{u};
  Rk4Workspace ws;
  EXPECT_TRUE(rk4_simulate(*m, p.data(), x0.data(), grid, controls.data(), ws).finite);
  const double* xf = ws.nodes.data() + 2 * steps;
  const double e1 = xf[0] - (u + (x10 - u) * std::cos(tau) + x20 * std::sin(tau));
  const double e2 = xf[1] - (-(x10 - u) * std::sin(tau) + x20 * std::cos(tau));
  return std::hypot(e1, e2);
}

TEST(Rk4, FourthOrderOnTheHarmonicOscillator) {
  double previous = oscillator_error(8);
  for (int steps : {16, 32, 64}) {
    const double e = oscillator_error(steps);
    const double ratio = previous / e;
    EXPECT_GT(ratio, 14.0) << steps << " steps";
    EXPECT_LT(ratio, 18.0) << steps << " steps";
    previous = e;
  }
}

TEST(Rk4, ExactOnTheDoubleIntegratorUnderPiecewiseConstantControl) {
  // The solution is a piecewise quadratic in t, which RK4 integrates exactly.
  const ModelPtr m = ModelRegistry::builtin().create("double_integrator");
  const std::vector<double> x0{1.0, 0.0}, u{-1.0, 1.0};
  const TimeGrid grid{2.0, 2, 3};
  Rk4Workspace ws;
  ASSERT_TRUE(rk4_simulate(*m, nullptr, x0.data(), grid, u.data(), ws).finite);
  const double* xf = ws.nodes.data() + 2 * grid.steps();
  EXPECT_NEAR(xf[0], 0.0, 1e-15);  // bang-bang from (1, 0) reaches the origin at τ = 2
  EXPECT_NEAR(xf[1], 0.0, 1e-15);
  EXPECT_NEAR(ws.nodes[2 * 3], 0.5, 1e-15);  // x1(1) = 1 - ½
}

TEST(Rk4, ReportsABlowUpInsteadOfReturningGarbage) {
  const ModelPtr m = ModelRegistry::builtin().create("budworm");
  const std::vector<double> x0{1e4, 0.0, 3000.0};  // zero foliage: x3' divides by zero
  const std::vector<double> u{0.0};
  const std::vector<double> p = m->info().default_parameters();
  Rk4Workspace ws;
  const Rk4Result r = rk4_simulate(*m, p.data(), x0.data(), TimeGrid{1.0, 1, 4}, u.data(), ws);
  EXPECT_FALSE(r.finite);
  EXPECT_EQ(r.failed_step, 0);
}

// The terminal problem of a model's example, with random interior controls.
struct Case {
  TerminalProblem problem;
  std::vector<double> u;
};

// The built-in models and one non-autonomous model registered from outside models/.
const ModelRegistry& registry_with_test_models() {
  static const ModelRegistry r = [] {
    ModelRegistry reg = ModelRegistry::builtin();
    static const ModelPtr pendulum = make_autodiff_model<testing::ForcedPendulum>();
    reg.add("forced_pendulum", [] { return pendulum; });
    return reg;
  }();
  return r;
}

Case example_case(const std::string& name, int intervals, int steps_per_interval, unsigned seed) {
  const ModelPtr m = registry_with_test_models().create(name);
  const ModelInfo& info = m->info();
  TerminalProblemData d;
  d.model = m;
  d.x0 = info.example.x0;
  d.target = info.example.target;
  if (name == "budworm") d.weights = {1e-3, 1.0, 1e-3};  // states differ by 4 orders
  d.grid = TimeGrid{info.example.tau, intervals, steps_per_interval};
  TerminalProblem problem(d);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.1, 0.9);
  std::vector<double> u(problem.num_variables());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double lo = problem.lower_bounds()[k], hi = problem.upper_bounds()[k];
    u[k] = lo + unit(rng) * (hi - lo);
  }
  return {problem, u};
}

class AdjointEveryModel : public ::testing::TestWithParam<std::string> {};

TEST_P(AdjointEveryModel, GradientWithRespectToControlsMatchesFiniteDifferences) {
  for (int s : {1, 3}) {
    Case c = example_case(GetParam(), 12, s, 7u + s);
    Rk4Workspace ws;
    std::vector<double> g(c.u.size());
    const double J = c.problem.cost_gradient(c.u.data(), g.data(), ws);
    ASSERT_TRUE(std::isfinite(J));
    const auto fd =
        testing::central_gradient([&](const std::vector<double>& u) { return c.problem.cost(u.data(), ws); }, c.u);
    EXPECT_LT(testing::relative_error(g, fd), 1e-6) << GetParam() << ", s = " << s;
  }
}

TEST_P(AdjointEveryModel, GradientWithRespectToFinalTimeAndInitialStateMatchesFiniteDifferences) {
  Case c = example_case(GetParam(), 10, 2, 11u);
  const TerminalProblemData& d = c.problem.data();
  Rk4Workspace ws;
  std::vector<double> g(c.u.size()), gx0(d.x0.size());
  double dJdtau = 0.0;
  ASSERT_TRUE(std::isfinite(c.problem.cost_gradient(c.u.data(), g.data(), ws, &dJdtau)));
  const auto fd_tau = testing::central_gradient(
      [&](const std::vector<double>& t) { return c.problem.with_tau(t[0]).cost(c.u.data(), ws); }, {d.grid.tau});
  EXPECT_LT(testing::relative_error({dJdtau}, fd_tau), 1e-6) << GetParam();

  // ∂J/∂x0 is the discrete costate at t = 0.
  c.problem.cost_gradient(c.u.data(), g.data(), ws);
  const std::vector<double> psi0(ws.costate.begin(), ws.costate.begin() + d.x0.size());
  const auto fd_x0 = testing::central_gradient(
      [&](const std::vector<double>& x0) {
        TerminalProblemData e = d;
        e.x0 = x0;
        return TerminalProblem(e).cost(c.u.data(), ws);
      },
      d.x0);
  EXPECT_LT(testing::relative_error(psi0, fd_x0), 1e-6) << GetParam();
}

INSTANTIATE_TEST_SUITE_P(Registry, AdjointEveryModel, ::testing::ValuesIn(registry_with_test_models().names()),
                         [](const auto& info) { return info.param; });

TEST(Adjoint, FinalCostateIsTheWeightedTerminalResidual) {
  Case c = example_case("cylindrical_robot", 8, 1, 3u);
  Rk4Workspace ws;
  std::vector<double> g(c.u.size()), r(4);
  c.problem.cost_gradient(c.u.data(), g.data(), ws);
  c.problem.residual(ws, r.data());
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(ws.costate[8 * 4 + i], r[i]);  // ψ(τ) = x(τ) − x_d
}

}  // namespace
}  // namespace attain

namespace attain {
namespace {

TEST(TerminalProblem, ResidualJacobianMatchesFiniteDifferences) {
  for (const std::string name : {"cylindrical_robot", "budworm", "two_link_arm"}) {
    Case c = example_case(name, 8, 2, 5u);
    const int n = c.problem.num_states();
    const std::size_t V = c.u.size();
    Rk4Workspace ws;
    std::vector<double> r(n), S(n * V);
    const double J = c.problem.residual_jacobian(c.u.data(), r.data(), S.data(), ws);
    ASSERT_TRUE(std::isfinite(J));
    for (int i = 0; i < n; ++i) {
      const auto fd = testing::central_gradient(
          [&](const std::vector<double>& u) {
            std::vector<double> ri(n);
            c.problem.cost(u.data(), ws);
            c.problem.residual(ws, ri.data());
            return ri[i];
          },
          c.u);
      const std::vector<double> row(S.begin() + i * V, S.begin() + (i + 1) * V);
      EXPECT_LT(testing::relative_error(row, fd), 1e-6) << name << " row " << i;
    }
  }
}

// make_autodiff_model's compiled integrator and the generic one over the same
// Model's virtual interface run the same kernels on the same arithmetic: the same
// trajectory, costate and gradient, bit for bit as long as the compiler contracts
// no multiply-add differently in the inlined and the virtual right-hand side
// (no FMA in the default x86-64 build; otherwise to rounding).
TEST(Rk4, CompiledAndGenericIntegratorsAgree) {
  for (const auto& name : registry_with_test_models().names()) {
    Case c = example_case(name, 12, 2, 3u);
    const ModelPtr compiled = c.problem.data().model;
    TerminalProblemData d = c.problem.data();
    d.model = ModelPtr(compiled.dynamics());  // a bare Model: the generic integrator
    const TerminalProblem generic(d);
    ASSERT_NE(&generic.integrator(), &c.problem.integrator());
    Rk4Workspace wc, wg;
    std::vector<double> gc(c.u.size()), gg(c.u.size());
    double tc = 0.0, tg = 0.0;
    const double Jc = c.problem.cost_gradient(c.u.data(), gc.data(), wc, &tc);
    const double Jg = generic.cost_gradient(c.u.data(), gg.data(), wg, &tg);
    ASSERT_TRUE(std::isfinite(Jc)) << name;
#ifdef __FMA__
    EXPECT_NEAR(Jg, Jc, 1e-12 * std::abs(Jc)) << name;
    EXPECT_LT(testing::relative_error(gg, gc), 1e-10) << name;
#else
    EXPECT_EQ(Jg, Jc) << name;
    EXPECT_EQ(tg, tc) << name;
    EXPECT_EQ(wg.nodes, wc.nodes) << name;
    EXPECT_EQ(wg.costate, wc.costate) << name;
    EXPECT_EQ(gg, gc) << name;
#endif
    // The residual Jacobian: the compiled integrator's n reverse sweeps side by side
    // against the generic one's n sweeps one after the other.
    const int n = c.problem.num_states();
    std::vector<double> rc(n), rg(n), Sc(n * c.u.size()), Sg(n * c.u.size());
    ASSERT_TRUE(std::isfinite(c.problem.residual_jacobian(c.u.data(), rc.data(), Sc.data(), wc)));
    ASSERT_TRUE(std::isfinite(generic.residual_jacobian(c.u.data(), rg.data(), Sg.data(), wg)));
#ifdef __FMA__
    EXPECT_LT(testing::relative_error(Sg, Sc), 1e-10) << name;
#else
    EXPECT_EQ(Sg, Sc) << name;
#endif
  }
}

// A model that implements only the virtual interface (as a plugin would) gets
// the generic integrator when it becomes a ModelPtr.
TEST(Rk4, ABareModelRunsThroughTheGenericIntegrator) {
  class Decay final : public Model {
   public:
    Decay() : Model(info_()) {}
    void rhs(double, const double* x, const double* u, const double*, double* dx) const override {
      dx[0] = -x[0] + u[0];
    }
    void rhs_jacobian(double, const double* x, const double* u, const double*, double* dx, double* fx, double* fu,
                      double* ft) const override {
      dx[0] = -x[0] + u[0];
      fx[0] = -1.0;
      fu[0] = 1.0;
      ft[0] = 0.0;
    }
    void rhs_parameter_jacobian(double, const double* x, const double* u, const double*, double* dx, double* fx,
                                double*) const override {
      dx[0] = -x[0] + u[0];
      fx[0] = -1.0;
    }

   private:
    static ModelInfo info_() {
      ModelInfo i;
      i.name = "decay";
      i.states = {{"x", "1", ""}};
      i.controls = {{{"u", "1", ""}, -1.0, 1.0}};
      return i;
    }
  };
  TerminalProblemData d;
  d.model = std::make_shared<const Decay>();
  d.x0 = {1.0};
  d.target = {0.0};
  d.grid = TimeGrid{1.0, 4, 2};
  const TerminalProblem problem(d);
  const std::vector<double> u{0.1, -0.2, 0.3, 0.0};
  Rk4Workspace ws;
  std::vector<double> g(u.size());
  ASSERT_TRUE(std::isfinite(problem.cost_gradient(u.data(), g.data(), ws)));
  const auto fd =
      testing::central_gradient([&](const std::vector<double>& v) { return problem.cost(v.data(), ws); }, u);
  EXPECT_LT(testing::relative_error(g, fd), 1e-6);
}

}  // namespace
}  // namespace attain
