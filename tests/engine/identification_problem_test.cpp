// Identification: CVODES against RK4, sensitivities and the residual Jacobian
// against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"
#include "engine/integrators/rk4.hpp"
#include "engine/problems/identification_problem.hpp"
#include "models/registry.hpp"
#include "support/finite_difference.hpp"

namespace attain {
namespace {

InputSignal robot_input() {
  // A bang pattern that excites both joints: F and T switch at different times.
  return InputSignal::piecewise_constant({0.0, 0.3, 0.7, 1.1}, {10, 3, -10, 3, -10, -3, 10, -3}, 2);
}

IdentificationProblemData robot_problem() {
  IdentificationProblemData d;
  d.model = ModelRegistry::builtin().create("cylindrical_robot");
  d.x0 = {0.15, 0.0, 0.0, 0.0};
  d.input = robot_input();
  for (int k = 1; k <= 20; ++k) d.data.t.push_back(0.075 * k);
  d.data.y.assign(20 * 4, 0.1);  // any data: the derivative checks do not care
  const ModelInfo& info = d.model->info();
  for (const char* name : {"m_k", "m_l", "d0", "M_z", "M_c"}) {
    const int i = info.parameter_index(name);
    d.estimated.push_back({name, i, 0.01, 20.0, ParameterScale::kLinear});
  }
  d.estimated[2].scale = ParameterScale::kLog;  // exercise the chain rule ∂α/∂θ = α
  d.cvodes.rtol = 1e-10;
  d.cvodes.atol = 1e-12;
  return d;
}

TEST(Cvodes, MatchesFineRk4UnderAPiecewiseConstantInput) {
  for (const bool dopri5 : {false, true}) {
    SCOPED_TRACE(dopri5 ? "dopri5" : "cvodes");
    IdentificationProblemData d = robot_problem();
    d.cvodes.dopri5 = dopri5;
    const IdentificationProblem p(d);
    auto integrator = p.make_integrator();
    const std::vector<double> params = p.data().model->info().default_parameters();
    std::vector<double> x(20 * 4);
    const IntegrationStatus st =
        integrator->integrate(params.data(), p.data().x0.data(), p.data().input, p.data().data.t, x.data(), nullptr);
    ASSERT_TRUE(st.ok) << st.message;
    // RK4 with the breakpoints on interval boundaries: 1.5 s in 0.0025 s intervals.
    const ModelPtr m = p.data().model;
    const int N = 600;
    std::vector<double> u(N * 2);
    for (int j = 0; j < N; ++j) p.data().input.eval((j + 0.5) * 0.0025, &u[2 * j]);
    Rk4Workspace ws;
    rk4_simulate(*m, params.data(), p.data().x0.data(), TimeGrid{1.5, N, 4}, u.data(), ws);
    for (int k = 0; k < 20; ++k) {
      const int node = (k + 1) * 30 * 4;  // t_k = 0.075 (k+1) = 30 intervals of 4 steps
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(x[k * 4 + i], ws.nodes[node * 4 + i], 1e-7) << k << "," << i;
    }
  }
}

// The steps follow the states' error alone: asking for sensitivities changes no
// state, so an optimiser's cost-only and cost-and-Jacobian evaluations agree.
TEST(Dopri5, StatesAreTheSameWithAndWithoutSensitivities) {
  IdentificationProblemData d = robot_problem();
  d.cvodes.dopri5 = true;
  d.cvodes.rtol = 1e-6;  // loose: many step-size decisions
  const IdentificationProblem p(d);
  auto integrator = p.make_integrator();
  std::vector<double> alpha;
  for (const auto& e : p.data().estimated) alpha.push_back(p.data().parameters[e.index] * 1.3);
  const std::vector<double> theta = p.theta_from_alpha(alpha);
  const int R = p.num_residuals(), q = p.num_parameters();
  std::vector<double> r_alone(R), r_with(R), S(static_cast<std::size_t>(R) * q);
  const double J_alone = p.residuals(theta.data(), r_alone.data(), nullptr, *integrator);
  const double J_with = p.residuals(theta.data(), r_with.data(), S.data(), *integrator);
  EXPECT_EQ(J_alone, J_with);
  EXPECT_EQ(r_alone, r_with);
}

TEST(Cvodes, ResidualJacobianMatchesFiniteDifferences) {
  for (const int method : {0, 1, 2})  // BDF with Newton, Adams with fixed point, Dormand–Prince
    for (const std::string model : {"cylindrical_robot", "budworm"}) {
      const bool adams_fixed_point = method == 1;
      IdentificationProblemData d = robot_problem();
      d.cvodes.bdf = d.cvodes.newton = !adams_fixed_point;
      d.cvodes.dopri5 = method == 2;
      if (model == "budworm") {
        d.model = ModelRegistry::builtin().create("budworm");
        d.x0 = {10000.0, 0.2, 3000.0};
        d.input = InputSignal::sines({0.5}, {0.3}, {2.0}, {0.0});  // smooth input
        d.data.t.clear();
        for (int k = 1; k <= 15; ++k) d.data.t.push_back(0.2 * k);
        d.data.y.assign(15 * 3, 1.0);
        d.data.weights = {1e-3, 1.0, 1e-3};
        d.estimated.clear();
        const ModelInfo& info = d.model->info();
        for (const char* name : {"a", "beta", "gamma"})
          d.estimated.push_back({name, info.parameter_index(name), 1e-4, 10.0, ParameterScale::kLog});
      }
      const IdentificationProblem p(d);
      auto integrator = p.make_integrator();
      std::vector<double> alpha;
      for (const auto& e : p.data().estimated) alpha.push_back(p.data().parameters[e.index] * 1.05);
      const std::vector<double> theta = p.theta_from_alpha(alpha);
      const int R = p.num_residuals(), q = p.num_parameters();
      std::vector<double> r(R), S(R * q);
      const std::string label = model + (method == 2         ? " (dopri5)"
                                         : adams_fixed_point ? " (Adams, fixed point)"
                                                             : " (BDF, Newton)");
      ASSERT_TRUE(std::isfinite(p.residuals(theta.data(), r.data(), S.data(), *integrator))) << label;
      for (int j = 0; j < q; ++j) {
        std::vector<double> fd(R), col(R);
        std::vector<double> tp = theta, tm = theta;
        const double h = 1e-5 * std::max(1.0, std::abs(theta[j]));
        tp[j] += h;
        tm[j] -= h;
        std::vector<double> rp(R), rm(R);
        p.residuals(tp.data(), rp.data(), nullptr, *integrator);
        p.residuals(tm.data(), rm.data(), nullptr, *integrator);
        for (int i = 0; i < R; ++i) {
          fd[i] = (rp[i] - rm[i]) / (2 * h);
          col[i] = S[i * q + j];
        }
        EXPECT_LT(testing::relative_error(col, fd), 1e-5) << label << " parameter " << j;
      }
    }
}

TEST(IdentificationInput, RejectsBadDataAndParameters) {
  auto expect_error = [](IdentificationProblemData d, const std::string& fragment) {
    try {
      IdentificationProblem p(std::move(d));
      ADD_FAILURE() << "accepted; expected '" << fragment << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  auto d = robot_problem();
  d.data.y[7] = std::nan("");
  expect_error(d, "data values[7]: nan is not a finite number");
  d = robot_problem();
  d.data.t[3] = d.data.t[2];
  expect_error(d, "data times must increase");
  d = robot_problem();
  d.data.y.pop_back();
  expect_error(d, "the data have 79 values");
  d = robot_problem();
  d.estimated[0].lower = 30.0;
  expect_error(d, "estimate.lower: parameter 'm_k' has lower bound 30 above its upper bound 20");
  d = robot_problem();
  d.estimated[2].lower = 0.0;
  expect_error(d, "is on a log scale, so its lower bound must be positive");
  d = robot_problem();
  d.estimated.clear();
  expect_error(d, "estimate.names: give at least one parameter to estimate");
  d = robot_problem();
  d.estimated.push_back(d.estimated[1]);
  expect_error(d, "estimate.names: parameter '" + d.estimated[1].name + "' is named twice");
}

}  // namespace
}  // namespace attain
