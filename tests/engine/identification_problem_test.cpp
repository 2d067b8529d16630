// Identification: CVODES against RK4, sensitivities and the residual Jacobian
// against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"
#include "engine/integrators/rk4.hpp"
#include "engine/problems/identification_problem.hpp"
#include "models/inline/observables.hpp"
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
  Experiment& x = d.experiments.emplace_back();
  x.x0 = {0.15, 0.0, 0.0, 0.0};
  x.input = robot_input();
  for (int k = 1; k <= 20; ++k) x.data.t.push_back(0.075 * k);
  x.data.y.assign(20 * 4, 0.1);  // any data: the derivative checks do not care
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

// Each column of S at θ against central differences of r (step 1e-5·max(1, |θ_j|)),
// relative error below 1e-5.
void expect_columns_match_central_differences(const IdentificationProblem& p, const std::vector<double>& theta,
                                              const std::vector<double>& S, IdentificationWorkspace& workspace,
                                              const std::string& label) {
  const int R = p.num_residuals(), q = p.num_parameters();
  for (int j = 0; j < q; ++j) {
    const double h = 1e-5 * std::max(1.0, std::abs(theta[j]));
    std::vector<double> tp = theta, tm = theta, rp(R), rm(R), col(R), fd(R);
    tp[j] += h;
    tm[j] -= h;
    p.residuals(tp.data(), rp.data(), nullptr, workspace);
    p.residuals(tm.data(), rm.data(), nullptr, workspace);
    for (int i = 0; i < R; ++i) {
      fd[i] = (rp[i] - rm[i]) / (2 * h);
      col[i] = S[static_cast<std::size_t>(i) * q + j];
    }
    EXPECT_LT(testing::relative_error(col, fd), 1e-5) << label << ": " << p.data().estimated[j].name;
  }
}

// The problem's constructor refuses d with a message holding `fragment`.
void expect_refused(IdentificationProblemData d, const std::string& fragment) {
  try {
    IdentificationProblem p(std::move(d));
    ADD_FAILURE() << "accepted; expected '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(Cvodes, MatchesFineRk4UnderAPiecewiseConstantInput) {
  for (const bool dopri5 : {false, true}) {
    SCOPED_TRACE(dopri5 ? "dopri5" : "cvodes");
    IdentificationProblemData d = robot_problem();
    d.cvodes.dopri5 = dopri5;
    const IdentificationProblem p(d);
    auto workspace = p.make_workspace();
    const Experiment& ex = p.data().experiments[0];
    const std::vector<double> params = p.data().model->info().default_parameters();
    std::vector<double> x(20 * 4);
    const IntegrationStatus st =
        workspace->integrators[0]->integrate(params.data(), ex.x0.data(), ex.input, ex.data.t, x.data(), nullptr);
    ASSERT_TRUE(st.ok) << st.message;
    // RK4 with the breakpoints on interval boundaries: 1.5 s in 0.0025 s intervals.
    const ModelPtr m = p.data().model;
    const int N = 600;
    std::vector<double> u(N * 2);
    for (int j = 0; j < N; ++j) ex.input.eval((j + 0.5) * 0.0025, &u[2 * j]);
    Rk4Workspace ws;
    rk4_simulate(*m, params.data(), ex.x0.data(), TimeGrid{1.5, N, 4}, u.data(), ws);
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
  auto integrator = p.make_workspace();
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
        Experiment& x = d.experiments[0];
        x.x0 = {10000.0, 0.2, 3000.0};
        x.input = InputSignal::sines({0.5}, {0.3}, {2.0}, {0.0});  // smooth input
        x.data.t.clear();
        for (int k = 1; k <= 15; ++k) x.data.t.push_back(0.2 * k);
        x.data.y.assign(15 * 3, 1.0);
        x.data.weights = {1e-3, 1.0, 1e-3};
        d.estimated.clear();
        const ModelInfo& info = d.model->info();
        for (const char* name : {"a", "beta", "gamma"})
          d.estimated.push_back({name, info.parameter_index(name), 1e-4, 10.0, ParameterScale::kLog});
      }
      const IdentificationProblem p(d);
      auto integrator = p.make_workspace();
      std::vector<double> alpha;
      for (const auto& e : p.data().estimated) alpha.push_back(p.data().parameters[e.index] * 1.05);
      const std::vector<double> theta = p.theta_from_alpha(alpha);
      const int R = p.num_residuals(), q = p.num_parameters();
      std::vector<double> r(R), S(R * q);
      const std::string label = model + (method == 2         ? " (dopri5)"
                                         : adams_fixed_point ? " (Adams, fixed point)"
                                                             : " (BDF, Newton)");
      ASSERT_TRUE(std::isfinite(p.residuals(theta.data(), r.data(), S.data(), *integrator))) << label;
      expect_columns_match_central_differences(p, theta, S, *integrator, label);
    }
}

TEST(IdentificationInput, RejectsBadDataAndParameters) {
  auto d = robot_problem();
  d.experiments[0].data.y[7] = INFINITY;
  expect_refused(d, "data values[7]: inf is not a finite number (a missing value is NaN)");
  d = robot_problem();
  d.experiments[0].data.t[3] = d.experiments[0].data.t[2];
  expect_refused(d, "data times must increase");
  d = robot_problem();
  d.experiments[0].data.y.pop_back();
  expect_refused(d, "the data have 79 values");
  d = robot_problem();
  d.estimated[0].lower = 30.0;
  expect_refused(d, "estimate.lower: parameter 'm_k' has lower bound 30 above its upper bound 20");
  d = robot_problem();
  d.estimated[2].lower = 0.0;
  expect_refused(d, "is on a log scale, so its lower bound must be positive");
  d = robot_problem();
  d.estimated.clear();
  expect_refused(d, "estimate.names: give at least one parameter to estimate");
  d = robot_problem();
  d.estimated.push_back(d.estimated[1]);
  expect_refused(d, "estimate.names: parameter '" + d.estimated[1].name + "' is named twice");
}

namespace {

// The robot as a study of two experiments with every kind of estimated unknown: a shared
// parameter (log scale), one of the second experiment alone, an initial state of the first,
// a shared initial state, and two noise levels (one on a log scale), under Gaussian noise.
IdentificationProblemData robot_study() {
  IdentificationProblemData d = robot_problem();
  d.experiments[0].name = "radial";
  Experiment torque = d.experiments[0];
  torque.name = "torque";
  torque.input = InputSignal::piecewise_constant({0.0, 0.4, 1.0}, {0, 3, 0, -3, 0, 3}, 2);
  torque.data.t.clear();
  for (int k = 1; k <= 12; ++k) torque.data.t.push_back(0.1 * k);
  torque.data.y.assign(12 * 4, 0.2);
  torque.data.weights = {0.0, 0.0, 1.0, 1.0};
  d.experiments[0].data.weights = {1.0, 1.0, 1.0, 0.0};
  d.experiments.push_back(torque);
  for (Experiment& x : d.experiments) {
    x.data.noise.kind = NoiseKind::kGaussian;
    x.data.noise.sigma = {0.01, 0.02, 0.03, 0.04};
  }
  const ModelInfo& info = d.model->info();
  d.estimated = {
      {"m_l", info.parameter_index("m_l"), 0.1, 20.0, ParameterScale::kLog},
      {"d0@torque", info.parameter_index("d0"), 0.01, 2.0, ParameterScale::kLinear, EstimatedQuantity::kParameter, 1},
      {"x0.d@radial", 0, -1.0, 1.0, ParameterScale::kLinear, EstimatedQuantity::kInitialState, 0},
      {"x0.theta_dot", 3, -1.0, 1.0, ParameterScale::kLinear, EstimatedQuantity::kInitialState},
      {"sigma.theta", 2, 1e-3, 1.0, ParameterScale::kLog, EstimatedQuantity::kNoiseSigma},
      {"sigma.d", 0, 1e-3, 1.0, ParameterScale::kLinear, EstimatedQuantity::kNoiseSigma},
  };
  return d;
}

// −ln L of the study from its definition: Σ over experiments, observed states and samples
// of ½((x − y)/σ)² + ln(√(2π) σ), x integrated independently of the problem (CVODES at
// rtol 1e-10 with no sensitivities).
double negative_log_likelihood(const IdentificationProblemData& d, const std::vector<double>& alpha) {
  double nll = 0.0;
  for (std::size_t e = 0; e < d.experiments.size(); ++e) {
    const Experiment& x = d.experiments[e];
    std::vector<double> p = d.parameters, x0 = x.x0, sigma = x.data.noise.sigma;
    p[1] = alpha[0];
    if (e == 1) p[2] = alpha[1];
    if (e == 0) x0[0] = alpha[2];
    x0[3] = alpha[3];
    sigma[2] = alpha[4];
    sigma[0] = alpha[5];
    CvodesSensitivityIntegrator integrator(d.model.dynamics(), {}, d.cvodes);
    const std::size_t K = x.data.t.size();
    std::vector<double> traj(K * 4);
    EXPECT_TRUE(integrator.integrate(p.data(), x0.data(), x.input, x.data.t, traj.data(), nullptr).ok);
    for (std::size_t k = 0; k < K; ++k)
      for (int i = 0; i < 4; ++i) {
        if (x.data.weights[i] == 0.0) continue;
        const double z = (traj[k * 4 + i] - x.data.y[k * 4 + i]) / sigma[i];
        nll += x.data.noise.kind == NoiseKind::kLaplace ? std::abs(z) + std::log(2.0 * sigma[i])
                                                        : 0.5 * z * z + std::log(std::sqrt(2.0 * M_PI) * sigma[i]);
      }
  }
  return nll;
}

}  // namespace

// J + c is −ln L, estimated σ's ln σ terms included; its gradient Sᵀr agrees with central
// differences of −ln L; and every column of S (a shared and a per-experiment parameter,
// initial states, σ) with central differences of r, by each integrator.
TEST(IdentificationStudy, ResidualJacobianAndLikelihoodGradientAgreeWithCentralDifferences) {
  for (const int variant : {0, 1, 2}) {  // CVODES, Dormand–Prince; Gaussian noise, then Laplace
    const bool dopri5 = variant != 0, laplace = variant == 2;
    SCOPED_TRACE(laplace ? "laplace (dopri5)" : dopri5 ? "dopri5" : "cvodes");
    IdentificationProblemData d = robot_study();
    d.cvodes.dopri5 = dopri5;
    if (laplace)
      for (Experiment& x : d.experiments) x.data.noise.kind = NoiseKind::kLaplace;
    const IdentificationProblem p(d);
    ASSERT_EQ(p.num_experiments(), 2);
    // 20·3 + 12·2 data rows (the observed states at each sample), then one per estimated σ.
    ASSERT_EQ(p.num_residuals(), 20 * 3 + 12 * 2 + 2);
    auto workspace = p.make_workspace();
    const std::vector<double> alpha = {4.0, 0.4, 0.17, 0.3, 0.05, 0.015};
    const std::vector<double> theta = p.theta_from_alpha(alpha);
    const int R = p.num_residuals(), q = p.num_parameters();
    std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
    const double J = p.residuals(theta.data(), r.data(), S.data(), *workspace);
    ASSERT_TRUE(std::isfinite(J));
    EXPECT_NEAR(J + p.cost_offset(), negative_log_likelihood(p.data(), alpha), 1e-6 * std::abs(J));
    // d0@torque does not act on the radial experiment, x0.d@radial not on the torque one.
    for (int i = 0; i < p.residual_count(0); ++i) EXPECT_EQ(S[static_cast<std::size_t>(i) * q + 1], 0.0);
    for (int i = 0; i < p.residual_count(1); ++i)
      EXPECT_EQ(S[static_cast<std::size_t>(p.first_residual(1) + i) * q + 2], 0.0);
    std::vector<double> grad(q, 0.0);
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < q; ++j) grad[j] += S[static_cast<std::size_t>(i) * q + j] * r[i];
    expect_columns_match_central_differences(p, theta, S, *workspace, "S");
    for (int j = 0; j < q; ++j) {
      const double h = 1e-5 * std::max(1.0, std::abs(theta[j]));
      std::vector<double> tp = theta, tm = theta, rp(R), rm(R);
      tp[j] += h;
      tm[j] -= h;
      const double Jp = p.residuals(tp.data(), rp.data(), nullptr, *workspace);
      const double Jm = p.residuals(tm.data(), rm.data(), nullptr, *workspace);
      // The likelihood's gradient, from −ln L itself.
      const double nll_p = negative_log_likelihood(p.data(), p.alpha_from_theta(tp));
      const double nll_m = negative_log_likelihood(p.data(), p.alpha_from_theta(tm));
      EXPECT_NEAR(grad[j], (nll_p - nll_m) / (2 * h), 1e-4 * std::max(1.0, std::abs(grad[j]))) << d.estimated[j].name;
      EXPECT_NEAR(grad[j], (Jp - Jm) / (2 * h), 1e-5 * std::max(1.0, std::abs(grad[j]))) << d.estimated[j].name;
    }
  }
}

// One unknown in several places. d0 of both experiments as "d0@torque+d0@radial" is the
// shared d0, residual for residual and column for column; one noise level for two states
// has −ln L by its definition with that σ in both places, and S agrees with central
// differences.
TEST(IdentificationStudy, AnUnknownOfSeveralPlacesIsOneColumn) {
  IdentificationProblemData shared = robot_study();
  shared.estimated[1].name = "d0";
  shared.estimated[1].experiment = -1;
  IdentificationProblemData tied = robot_study();
  tied.estimated[1].name = "d0@torque+d0@radial";
  tied.estimated[1].also = {{EstimatedQuantity::kParameter, tied.estimated[1].index, 0}};
  const std::vector<double> alpha = {4.0, 0.4, 0.17, 0.3, 0.05, 0.015};
  {
    const IdentificationProblem a(shared), b(tied);
    ASSERT_EQ(a.num_residuals(), b.num_residuals());
    const int R = a.num_residuals(), q = a.num_parameters();
    std::vector<double> ra(R), rb(R), Sa(static_cast<std::size_t>(R) * q), Sb(Sa.size());
    auto wa = a.make_workspace();
    auto wb = b.make_workspace();
    const std::vector<double> theta = a.theta_from_alpha(alpha);
    EXPECT_EQ(a.residuals(theta.data(), ra.data(), Sa.data(), *wa),
              b.residuals(theta.data(), rb.data(), Sb.data(), *wb));
    for (int i = 0; i < R; ++i) EXPECT_EQ(ra[i], rb[i]) << "residual " << i;
    for (std::size_t i = 0; i < Sa.size(); ++i) EXPECT_EQ(Sa[i], Sb[i]) << "S entry " << i;
    EXPECT_TRUE(b.acts_on(1, 0) && b.acts_on(1, 1));
  }
  IdentificationProblemData one_sigma = robot_study();
  one_sigma.estimated[4].name = "sigma.theta+sigma.d";
  one_sigma.estimated[4].also = {{EstimatedQuantity::kNoiseSigma, 0, -1}};
  one_sigma.estimated.pop_back();
  const IdentificationProblem p(one_sigma);
  // One extra residual for the one σ (its ln σ terms over both states' samples).
  ASSERT_EQ(p.num_residuals(), 20 * 3 + 12 * 2 + 1);
  const std::vector<double> alpha5 = {4.0, 0.4, 0.17, 0.3, 0.03};
  const std::vector<double> theta = p.theta_from_alpha(alpha5);
  const int R = p.num_residuals(), q = p.num_parameters();
  std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
  auto workspace = p.make_workspace();
  const double J = p.residuals(theta.data(), r.data(), S.data(), *workspace);
  std::vector<double> both = alpha5;
  both.push_back(0.03);  // the helper's sigma.d: the same σ
  EXPECT_NEAR(J + p.cost_offset(), negative_log_likelihood(p.data(), both), 1e-6 * std::abs(J));
  expect_columns_match_central_differences(p, theta, S, *workspace, "S");
}

TEST(IdentificationStudy, RefusesUnknownsThatCollideOrAreNotThere) {
  IdentificationProblemData d = robot_study();
  d.estimated.push_back(d.estimated[0]);
  d.estimated.back().name = "m_l@radial";
  d.estimated.back().experiment = 0;
  expect_refused(d, "'m_l' and 'm_l@radial' estimate the same unknown");
  d = robot_study();
  d.estimated[5].index = 3;  // θ' is observed in neither experiment's likelihood … but in torque's
  d.experiments[1].data.weights[3] = 0.0;
  expect_refused(d, "'sigma.d' is the noise of an observable no experiment observes");
  d = robot_study();
  d.estimated[5].lower = 0.0;
  expect_refused(d, "'sigma.d' is a standard deviation, so its lower bound must be positive");
  d = robot_study();
  d.experiments[1].data.noise.kind = NoiseKind::kLeastSquares;
  expect_refused(d, "share one noise model");
  d = robot_study();
  d.experiments[1].x0.pop_back();
  expect_refused(d, "experiment[1].x0");
  d = robot_study();
  d.experiments[1].data.t[4] = 0.0;
  expect_refused(d, "experiment 'torque': data times must increase");
  d = robot_study();
  d.estimated[1].experiment = 2;
  expect_refused(d, "'d0@torque' belongs to experiment 2; the study has 2");
  d = robot_study();
  d.estimated[1].also = {{EstimatedQuantity::kParameter, d.estimated[1].index, -1}};
  expect_refused(d, "'d0@torque' names the same unknown twice in one experiment");
  d = robot_study();
  d.estimated[4].also = {{EstimatedQuantity::kNoiseSigma, 0, -1}};  // sigma.d is estimated on its own too
  expect_refused(d, "'sigma.theta' and 'sigma.d' estimate the same unknown");
}
// A missing value (NaN) is no residual; a state observed on a log scale is compared as
// T(x) − T(y), with S's chain rule dT/dx, checked against central differences, and data at
// or below 0 refused there.
TEST(IdentificationInput, MissingValuesAreNoResidualsAndLogDataAreComparedOnTheirScale) {
  IdentificationProblemData d = robot_problem();
  d.experiments[0].data.y[5] = std::nan("");
  d.experiments[0].data.y[10] = std::nan("");
  EXPECT_EQ(IdentificationProblem(d).num_residuals(), 20 * 4 - 2);

  d.model = ModelRegistry::builtin().create("budworm");
  Experiment& x = d.experiments[0];
  x.x0 = {10000.0, 0.2, 3000.0};
  x.input = InputSignal::sines({0.5}, {0.3}, {2.0}, {0.0});
  x.data.t.clear();
  x.data.y.clear();
  for (int k = 1; k <= 15; ++k) {
    x.data.t.push_back(0.2 * k);
    x.data.y.insert(x.data.y.end(), {9000.0 + 50 * k, 0.3, 2500.0});
  }
  x.data.y[4] = std::nan("");  // E at the second sample is missing
  x.data.noise.kind = NoiseKind::kGaussian;
  x.data.noise.sigma = {0.05, 0.1, 0.02};
  x.data.noise.transformation = {Transformation::kLog10, Transformation::kLog, Transformation::kLog10};
  d.estimated.clear();
  const ModelInfo& info = d.model->info();
  for (const char* name : {"a", "beta", "gamma"})
    d.estimated.push_back({name, info.parameter_index(name), 1e-4, 10.0, ParameterScale::kLog});
  d.estimated.push_back({"x0.E", 1, 0.01, 1.0, ParameterScale::kLinear, EstimatedQuantity::kInitialState});
  d.cvodes.rtol = 1e-10;
  d.cvodes.atol = 1e-12;
  const IdentificationProblem p(d);
  ASSERT_EQ(p.num_residuals(), 15 * 3 - 1);
  auto workspace = p.make_workspace();
  const std::vector<double> theta = p.theta_from_alpha({0.55, 1.1e-3, 0.95, 0.25});
  const int R = p.num_residuals(), q = p.num_parameters();
  std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
  ASSERT_TRUE(std::isfinite(p.residuals(theta.data(), r.data(), S.data(), *workspace)));
  // The first residual by hand: log10 of B(t_1) against log10 of its datum, over σ.
  std::vector<double> traj(15 * 3);
  CvodesSensitivityIntegrator plain(d.model.dynamics(), {}, d.cvodes);
  const std::vector<double> params = p.full_parameters(p.alpha_from_theta(theta));
  const std::vector<double> x0 = p.initial_state(p.alpha_from_theta(theta));
  ASSERT_TRUE(plain.integrate(params.data(), x0.data(), x.input, x.data.t, traj.data(), nullptr).ok);
  EXPECT_NEAR(r[0], (std::log10(traj[0]) - std::log10(9050.0)) / 0.05, 1e-7);
  EXPECT_NEAR(r[1], (std::log(traj[1]) - std::log(0.3)) / 0.1, 1e-7);
  // J + c is −ln L of the data y (log-normal densities, their ln y and ln(y ln 10) terms in).
  double nll = 0.0;
  const std::vector<double> sd = {0.05, 0.1, 0.02};
  for (int k = 0; k < 15; ++k)
    for (int i = 0; i < 3; ++i) {
      const double y = x.data.y[k * 3 + i];
      if (std::isnan(y)) continue;
      const bool natural = i == 1;
      const double z = ((natural ? std::log(traj[k * 3 + i]) : std::log10(traj[k * 3 + i])) -
                        (natural ? std::log(y) : std::log10(y))) /
                       sd[i];
      nll += 0.5 * z * z + std::log(std::sqrt(2.0 * M_PI) * sd[i]) + (natural ? std::log(y) : std::log(y * M_LN10));
    }
  double J = 0.0;
  for (double v : r) J += 0.5 * v * v;
  EXPECT_NEAR(J + p.cost_offset(), nll, 1e-6 * std::abs(nll));
  expect_columns_match_central_differences(p, theta, S, *workspace, "log scales, missing values");
  x.data.y[3] = 0.0;  // B's datum at the second sample: no log10
  try {
    (void)IdentificationProblem(d);
    ADD_FAILURE() << "accepted a datum of 0 on a log10 scale";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("data values[3]: 0 (B, row 2) is not positive, so it has no log10"),
              std::string::npos)
        << e.what();
  }
}

// Observables y = h(t, x, p, q): the budworm seen through a ratio of states on a log10
// scale, a calibrated index (its own scale and offset estimated) and an expression that
// reads a model parameter and t directly, in two experiments with a per-experiment offset
// and an estimated noise level. J + c against −ln L written out (h by hand), and every
// column of S (through x, through ∂h/∂p, through ∂h/∂q, σ) against central differences of r.
TEST(IdentificationObservables, ResidualJacobianAndLikelihoodAgreeWithTheirDefinitions) {
  IdentificationProblemData d;
  d.model = ModelRegistry::builtin().create("budworm");
  const ModelInfo& info = d.model->info();
  Parameter scale, offset;
  scale.name = "scale";
  scale.default_value = 0.8;
  offset.name = "offset";
  offset.default_value = 0.1;
  const auto observable = [](const std::string& name, const std::string& formula) {
    inline_model::ObservableDefinition o;
    o.output.name = name;
    o.formula.expression = formula;
    return o;
  };
  d.observation = inline_model::make_expression_observation(
      {observable("larvae", "B / S"), observable("greenness", "scale*E + offset"),
       observable("decaying", "S * exp(-gamma*t) / 1000")},
      info, {scale, offset}, "spec.toml");
  for (int e = 0; e < 2; ++e) {
    Experiment& x = d.experiments.emplace_back();
    x.name = e == 0 ? "light" : "heavy";
    x.x0 = {10000.0, e == 0 ? 0.2 : 0.6, 3000.0};
    x.input = InputSignal::constant({e == 0 ? 0.2 : 0.6});
    for (int k = 1; k <= 12; ++k) {
      x.data.t.push_back(0.4 * k);
      x.data.y.insert(x.data.y.end(), {3.0 - 0.1 * k, 0.3 + 0.01 * k, 2.0 + 0.05 * k});
    }
    x.data.y[4] = std::nan("");  // greenness at the second sample is missing
    x.data.noise.kind = NoiseKind::kGaussian;
    x.data.noise.sigma = {0.02, 0.01, 0.05};
    x.data.noise.transformation = {Transformation::kLog10, Transformation::kLinear, Transformation::kLinear};
  }
  d.estimated = {
      {"a", info.parameter_index("a"), 0.05, 5.0, ParameterScale::kLog},
      {"gamma", info.parameter_index("gamma"), 0.1, 10.0, ParameterScale::kLog},  // in f and in h
      {"x0.E@heavy", 1, 0.05, 1.0, ParameterScale::kLinear, EstimatedQuantity::kInitialState, 1},
      {"scale", 0, 0.1, 10.0, ParameterScale::kLog, EstimatedQuantity::kObservationParameter},
      {"offset@light", 1, -1.0, 1.0, ParameterScale::kLinear, EstimatedQuantity::kObservationParameter, 0},
      {"sigma.greenness", 1, 1e-3, 1.0, ParameterScale::kLog, EstimatedQuantity::kNoiseSigma},
  };
  const std::vector<double> alpha = {0.55, 1.1, 0.5, 0.7, 0.05, 0.02};
  for (const bool dopri5 : {false, true}) {
    SCOPED_TRACE(dopri5 ? "dopri5" : "cvodes");
    d.cvodes.dopri5 = dopri5;
    d.cvodes.rtol = 1e-10;
    d.cvodes.atol = 1e-12;
    const IdentificationProblem p(d);
    ASSERT_EQ(p.num_residuals(), 2 * (12 * 3 - 1) + 1);
    auto workspace = p.make_workspace();
    const std::vector<double> theta = p.theta_from_alpha(alpha);
    const int R = p.num_residuals(), q = p.num_parameters();
    std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
    const double J = p.residuals(theta.data(), r.data(), S.data(), *workspace);
    ASSERT_TRUE(std::isfinite(J));

    // −ln L from its definition, x integrated without sensitivities and h written out.
    double nll = 0.0;
    for (int e = 0; e < 2; ++e) {
      const Experiment& x = d.experiments[e];
      std::vector<double> params = d.parameters.empty() ? info.default_parameters() : d.parameters;
      params[0] = alpha[0];
      params[6] = alpha[1];
      std::vector<double> x0 = x.x0;
      if (e == 1) x0[1] = alpha[2];
      const double sc = alpha[3], off = e == 0 ? alpha[4] : 0.1;
      const std::vector<double> sigma = {0.02, alpha[5], 0.05};
      CvodesSensitivityIntegrator plain(d.model.dynamics(), {}, d.cvodes);
      std::vector<double> traj(12 * 3);
      ASSERT_TRUE(plain.integrate(params.data(), x0.data(), x.input, x.data.t, traj.data(), nullptr).ok);
      for (int k = 0; k < 12; ++k) {
        const double B = traj[k * 3], E = traj[k * 3 + 1], Sb = traj[k * 3 + 2], t = x.data.t[k];
        const double h[3] = {std::log10(B / Sb), sc * E + off, Sb * std::exp(-alpha[1] * t) / 1000.0};
        for (int o = 0; o < 3; ++o) {
          const double y = x.data.y[k * 3 + o];
          if (std::isnan(y)) continue;
          const double z = (h[o] - (o == 0 ? std::log10(y) : y)) / sigma[o];
          nll += 0.5 * z * z + std::log(std::sqrt(2.0 * M_PI) * sigma[o]) + (o == 0 ? std::log(y * M_LN10) : 0.0);
        }
      }
    }
    EXPECT_NEAR(J + p.cost_offset(), nll, 1e-7 * std::abs(nll));
    // offset@light does not act on the heavy experiment.
    for (int i = 0; i < p.residual_count(1); ++i)
      EXPECT_EQ(S[static_cast<std::size_t>(p.first_residual(1) + i) * q + 4], 0.0);
    expect_columns_match_central_differences(p, theta, S, *workspace, "observables");
  }
  // The data's columns are the observables: their count, not the states'.
  IdentificationProblemData wrong = d;
  wrong.experiments[0].data.noise.sigma.pop_back();
  expect_refused(wrong, "noise.sigma");
  wrong = d;
  wrong.estimated[3].index = 2;  // the observables have two parameters
  expect_refused(wrong, "has no observable parameter for 'scale'");
}

}  // namespace
}  // namespace attain
