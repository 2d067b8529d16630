// The identification's noise models (a Gaussian likelihood: the least-squares cost in
// units of σ plus its constant) and the profile likelihoods built on them: the budworm
// with known noise, the robot's flat and identifiable directions, held combinations.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "engine/errors.hpp"
#include "engine/problems/identification_problem.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"
#include "support/identification_runs.hpp"
#include "support/trace_checks.hpp"
#include "sweeps/identification/held_combination.hpp"
#include "sweeps/identification/multistart.hpp"
#include "sweeps/identification/profile.hpp"
#include "sweeps/identification/refined_estimate.hpp"

namespace attain {
namespace {

// The budworm's case B with noise of known σ, read as a Gaussian likelihood.
spec::IdentifySpec noisy_budworm(const std::string& noise_table, const std::string& data_extra = "") {
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("weights = [1e-4, 1.0, 1e-4]\n"), 28, "noise = [100.0, 0.01, 30.0]\nseed = 7\n" + data_extra);
  text += noise_table;
  // A file of its own per call: ctest runs this program's tests in parallel processes,
  // which would otherwise read each other's specs.
  static int calls = 0;
  const std::string path =
      ::testing::TempDir() + "/noisy_budworm_" + std::to_string(::getpid()) + "_" + std::to_string(calls++) + ".toml";
  std::ofstream(path) << text;
  try {
    spec::IdentifySpec s = data::read_identify_study(path, ModelRegistry::builtin());
    std::remove(path.c_str());
    return s;
  } catch (...) {
    std::remove(path.c_str());
    throw;
  }
}

TEST(NoiseModel, AGaussianLikelihoodIsTheLeastSquaresCostInUnitsOfSigmaPlusItsConstant) {
  spec::IdentifySpec s = noisy_budworm("[noise]\nmodel = \"gaussian\"\nsigma = [100.0, 0.01, 30.0]\n");
  s.config.threads = 2;
  const IdentificationProblem p(s.config.problem);
  const int K = 100, n = 3, q = 3;
  const double c = K * (std::log(std::sqrt(2 * M_PI) * 100.0) + std::log(std::sqrt(2 * M_PI) * 0.01) +
                        std::log(std::sqrt(2 * M_PI) * 30.0));
  EXPECT_NEAR(p.cost_offset(), c, 1e-9 * std::abs(c));
  // At the truth each residual is the noise over its σ: 2J ~ χ² with K·n degrees of freedom.
  const double J_true = cost_at(p, p.theta_from_alpha({0.5, 1e-3, 1.0}));
  EXPECT_NEAR(2 * J_true, K * n, 5 * std::sqrt(2.0 * K * n)) << "2J at the truth";
  // At the optimum, q degrees of freedom fewer (in expectation); the estimate within its
  // standard errors of the truth: (SᵀS)⁻¹ is the covariance of θ̂ under this model.
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  const StartResult& best = o.starts[o.best_start];
  EXPECT_LT(2 * best.cost, 2 * J_true);
  EXPECT_NEAR(2 * best.cost, K * n - q, 5 * std::sqrt(2.0 * K * n));
  Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> H(best.hessian.data());
  const Eigen::Matrix3d covariance = H.inverse();
  const std::vector<double> theta = p.theta_from_alpha(best.alpha), truth = p.theta_from_alpha({0.5, 1e-3, 1.0});
  for (int j = 0; j < q; ++j)
    EXPECT_LT(std::abs(theta[j] - truth[j]), 4 * std::sqrt(covariance(j, j))) << "parameter " << j;
}

// With σ_i estimated, −ln L is stationary in σ_i where σ_i² = RSS_i/K, the mean square of
// the state's residuals (∂/∂σ of RSS/(2σ²) + K ln σ): the closed form the multi-start's
// and the refinement's σ must reach, through the extra residual that carries K ln σ.
TEST(NoiseModel, AnEstimatedSigmaIsTheRootMeanSquareResidualAtTheOptimum) {
  spec::IdentifySpec s = load("identify_budworm_sigma_x0.toml");
  s.config.starts = 8;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  const RefinedEstimate refined = refine_best_estimate(s.config, o);
  ASSERT_TRUE(refined.solved) << refined.status.text();
  for (const bool refined_one : {false, true}) {
    const std::vector<double>& alpha = refined_one ? refined.alpha : o.starts[o.best_start].alpha;
    const IdentificationProblem p(s.config.problem);
    const Experiment& x = p.data().experiments[0];
    const std::vector<double> traj = simulate_states(
        p.data().model, p.data().cvodes,
        [&] {
          Experiment e = x;
          e.x0 = p.initial_state(alpha);
          return e;
        }(),
        p.full_parameters(alpha), x.data.t);
    const std::size_t K = x.data.t.size();
    for (std::size_t j = 0; j < alpha.size(); ++j) {
      const EstimatedParameter& e = p.data().estimated[j];
      if (e.quantity != EstimatedQuantity::kNoiseSigma) continue;
      double rss = 0.0;
      for (std::size_t k = 0; k < K; ++k) {
        const double d = traj[k * 3 + e.index] - x.data.y[k * 3 + e.index];
        rss += d * d;
      }
      // Measured 1e-7 relative for both: the local solves stop on J's relative decrease, and
      // J ≈ 1.8e3 changes by K·(δσ/σ)² ≈ 1e-12 of itself there; the σ's statistical spread
      // (its 95 % interval) is some 7 % of it.
      EXPECT_NEAR(alpha[j], std::sqrt(rss / K), 1e-6 * alpha[j]) << e.name << (refined_one ? " (refined)" : "");
    }
  }
}

// A constant observed K = 9 times (the double integrator at rest: x1 ≡ x1(0)), its value
// and noise level estimated. The maximum-likelihood answers are closed forms: Gaussian,
// the mean and the RMS deviation from it; Laplace, the median and the mean absolute
// deviation from it.
TEST(NoiseModel, ALevelAndItsNoiseHaveTheClosedFormMaximumLikelihoodEstimates) {
  const std::vector<double> y1 = {1.3, 0.2, 0.9, 1.1, 5.0, 0.7, 1.0, 1.6, 0.4};  // one outlier, 5.0
  for (const NoiseKind kind : {NoiseKind::kGaussian, NoiseKind::kLaplace}) {
    SCOPED_TRACE(to_string(kind));
    MultiStartConfig c;
    IdentificationProblemData& d = c.problem;
    d.model = ModelRegistry::builtin().create("double_integrator");
    Experiment& x = d.experiments.emplace_back();
    x.x0 = {0.0, 0.0};
    x.input = InputSignal::constant({0.0});
    for (std::size_t k = 0; k < y1.size(); ++k) {
      x.data.t.push_back(0.5 * static_cast<double>(k + 1));
      x.data.y.insert(x.data.y.end(), {y1[k], 0.0});
    }
    x.data.weights = {1.0, 0.0};
    x.data.noise.kind = kind;
    x.data.noise.sigma = {1.0, 1.0};
    d.estimated = {{"x0.x1", 0, -10.0, 10.0, ParameterScale::kLinear, EstimatedQuantity::kInitialState},
                   {"sigma.x1", 0, 1e-3, 100.0, ParameterScale::kLog, EstimatedQuantity::kNoiseSigma}};
    d.cvodes.dopri5 = true;
    c.starts = 6;
    c.threads = 2;
    const MultiStartOutcome o = run_multistart(c);
    ASSERT_GE(o.best_start, 0);
    const std::vector<double>& a = o.starts[o.best_start].alpha;
    std::vector<double> sorted = y1;
    std::sort(sorted.begin(), sorted.end());
    double level = 0.0, spread = 0.0;
    if (kind == NoiseKind::kGaussian) {
      for (double v : y1) level += v / static_cast<double>(y1.size());
      for (double v : y1) spread += (v - level) * (v - level) / static_cast<double>(y1.size());
      spread = std::sqrt(spread);
    } else {
      level = sorted[y1.size() / 2];
      for (double v : y1) spread += std::abs(v - level) / static_cast<double>(y1.size());
    }
    EXPECT_NEAR(a[0], level, 1e-6) << "the level";
    // The noise level to 1e-5: LM converges only linearly in it, as the Gauss–Newton model
    // of −ln L's K ln σ row under-curves (K + K²/ρ² against 2K in ln σ), and stops on J's
    // relative decrease; measured 9e-8 (Gaussian, 43 iterations) and 1.5e-6 (Laplace, 115).
    EXPECT_NEAR(a[1], spread, 1e-5 * spread) << "its noise";
    // −ln L at the optimum from its definition.
    const double K = static_cast<double>(y1.size());
    const double nll = kind == NoiseKind::kGaussian ? 0.5 * K + K * std::log(std::sqrt(2.0 * M_PI) * spread)
                                                    : K + K * std::log(2.0 * spread);
    EXPECT_NEAR(o.best_cost + IdentificationProblem(d).cost_offset(), nll, 1e-9 * std::abs(nll));
  }
}

TEST(NoiseModel, BadNoiseModelsAreRefusedNamingTheKey) {
  struct Case {
    std::string noise, data_extra, message;
  };
  for (const Case& c : {
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [100.0, 0.0, 30.0]\n", "",
                "noise] sigma[1]: 0 must be a positive"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [100.0, -1.0, 30.0]\n", "", "sigma[1]: -1 must be a positive"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [100.0, nan, 30.0]\n", "", "sigma"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [100.0, 30.0]\n", "", "sigma: has 2 values"},
           Case{"[noise]\nmodel = \"gaussian\"\n", "", "needs sigma"},
           Case{"[noise]\nmodel = \"laplace\"\n", "", "needs sigma, one Laplace scale b per state"},
           Case{"[noise]\nmodel = \"laplace\"\nsigma = [100.0, 0.0, 30.0]\n", "", "sigma[1]: 0 must be a positive"},
           Case{"[noise]\nmodel = \"gauss\"\n", "", "\"least_squares\", \"gaussian\" or \"laplace\""},
           Case{"[noise]\nsigma = [1.0, 1.0, 1.0]\n", "", "only a noise model has a sigma"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [1.0, 1.0, 1.0]\n", "weights = [1e-4, 1.0, 1e-4]\n",
                "weights[0]: 1e-04: with a noise model the weights only say which states are observed"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [1.0, 1.0, 1.0]\n", "form = \"integral\"\n",
                "form = \"sum\" with a noise model"},
       }) {
    try {
      (void)noisy_budworm(c.noise, c.data_extra);
      ADD_FAILURE() << "accepted: " << c.noise << c.data_extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace attain

namespace attain {
namespace {

ProfileConfig profile_of(const spec::IdentifySpec& s, const MultiStartOutcome& o) {
  ProfileConfig c;
  c.identification = s.config;
  const IdentificationProblem p(s.config.problem);
  c.theta_hat = p.theta_from_alpha(o.starts[o.best_start].alpha);
  c.best_cost = o.best_cost;
  c.hessian = o.starts[o.best_start].hessian;
  return c;
}

TEST(Profiles, ChiSquareQuantiles) {
  EXPECT_NEAR(chi2_quantile_1(0.95), 3.841458820694124, 1e-12);
  EXPECT_NEAR(chi2_quantile_1(0.99), 6.634896601021214, 1e-12);
  EXPECT_NEAR(chi2_quantile_1(0.6826894921370859), 1.0, 1e-12);
}

TEST(Profiles, BudwormWithKnownNoiseHasFiniteIntervalsAroundTheTruthAndNoThreadDependence) {
  spec::IdentifySpec s = noisy_budworm("[noise]\nmodel = \"gaussian\"\nsigma = [100.0, 0.01, 30.0]\n");
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  ProfileConfig c = profile_of(s, o);
  const ProfileOutcome a = run_profiles(c);
  EXPECT_DOUBLE_EQ(a.threshold, 0.5 * chi2_quantile_1(0.95));
  const IdentificationProblem p(s.config.problem);
  const std::vector<double> truth = p.theta_from_alpha({0.5, 1e-3, 1.0});
  ASSERT_EQ(a.profiles.size(), 3u);
  for (const ParameterProfile& prof : a.profiles) {
    const int j = prof.parameter;
    EXPECT_EQ(prof.lower_end, IntervalEnd::kCrossed) << j;
    EXPECT_EQ(prof.upper_end, IntervalEnd::kCrossed) << j;
    EXPECT_LT(prof.lower, c.theta_hat[j]);
    EXPECT_GT(prof.upper, c.theta_hat[j]);
    EXPECT_LE(prof.lower, truth[j]) << "parameter " << j;
    EXPECT_GE(prof.upper, truth[j]) << "parameter " << j;
    // Beside the Hessian's: near-quadratic profile, so about θ̂ ± 1.96 σ.
    Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> H(o.starts[o.best_start].hessian.data());
    const double sd = std::sqrt(H.inverse()(j, j));
    EXPECT_NEAR(prof.upper - prof.lower, 2 * 1.959964 * sd, 0.25 * 2 * 1.959964 * sd) << "parameter " << j;
  }
  // One thread: the same points, bit for bit.
  c.identification.threads = 1;
  const ProfileOutcome b = run_profiles(c);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    EXPECT_EQ(a.points[k].cost, b.points[k].cost) << k;
    EXPECT_EQ(a.points[k].theta, b.points[k].theta) << k;
    testing::expect_same_trace(a.points[k].trace, b.points[k].trace, "profile point " + std::to_string(k));
  }
}

TEST(Profiles, AStoppedProfileResumesToTheSamePoints) {
  spec::IdentifySpec s = noisy_budworm("[noise]\nmodel = \"gaussian\"\nsigma = [100.0, 0.01, 30.0]\n");
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  const ProfileConfig c = profile_of(s, o);
  const ProfileOutcome whole = run_profiles(c);
  std::vector<ProfilePoint> kept;
  EXPECT_THROW(run_profiles(
                   c, [&](const ProfilePoint& p) { kept.push_back(p); }, nullptr,
                   [&] { return kept.size() >= whole.points.size() / 2; }),
               RunStopped);
  ASSERT_FALSE(kept.empty());
  int solved = 0;
  const ProfileOutcome resumed = run_profiles(
      c, [&](const ProfilePoint&) { ++solved; }, &kept);
  EXPECT_EQ(solved + kept.size(), whole.points.size());
  ASSERT_EQ(resumed.points.size(), whole.points.size());
  for (std::size_t k = 0; k < whole.points.size(); ++k) EXPECT_EQ(resumed.points[k].cost, whole.points[k].cost) << k;
  for (std::size_t j = 0; j < whole.profiles.size(); ++j) {
    EXPECT_EQ(resumed.profiles[j].lower, whole.profiles[j].lower);
    EXPECT_EQ(resumed.profiles[j].upper, whole.profiles[j].upper);
  }
}

TEST(Profiles, TheRobotsMassProfileIsFlatAcrossItsBounds) {
  spec::IdentifySpec s = load("identify_cylindrical_robot.toml");
  s.config.starts = 8;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  ProfileConfig c = profile_of(s, o);
  c.parameters = {0};  // m_k
  c.step = 0.05;
  const ProfileOutcome r = run_profiles(c);
  ASSERT_EQ(r.profiles.size(), 1u);
  const ParameterProfile& prof = r.profiles[0];
  // Flat down to m_k's lower bound; up, until the others leave their bounds: with
  // m_l = 8.3 − m_k, m_l·d0 = 1.702 and M_z + M_c + m_l·d0² = 0.99965 held (the
  // combinations the dynamics depend on), M_z + M_c ≥ 0.002 needs m_l ≥ 1.702² /
  // 0.99765 = 2.9036, so the set of equally good parameters ends at m_k = 5.3964.
  EXPECT_EQ(prof.lower_end, IntervalEnd::kBound);
  EXPECT_EQ(prof.upper_end, IntervalEnd::kCrossed);
  const double edge = 8.3 - 1.702 * 1.702 / (0.28 + 0.09 + 4.6 * 0.37 * 0.37 - 0.002);
  EXPECT_NEAR(prof.upper, edge, c.step * 9.9 / 16) << "within a sixteenth of a step (0.05 of the range)";
  // Along it J stays at the noise-free optimum's floor and m_k + m_l stays at the truth:
  // the set of equally good parameters, mapped.
  for (int i : prof.points) {
    if (i < 0) continue;
    const ProfilePoint& pt = r.points[i];
    if (pt.value > edge) continue;
    EXPECT_LT(pt.cost, 1e-10) << "m_k = " << pt.value;
    EXPECT_NEAR(pt.theta[0] + pt.theta[1], 3.7 + 4.6, 1e-4) << "m_k = " << pt.value;
  }
}

TEST(Profiles, TheRobotsIdentifiableCombinationHasAFiniteIntervalAroundTheTruth) {
  spec::IdentifySpec s = load("identify_cylindrical_robot.toml");
  s.config.starts = 8;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  ProfileConfig c = profile_of(s, o);
  c.combinations = {{"m_k+m_l", {1, 1, 0, 0, 0}}};  // no parameters: the combination alone
  const ProfileOutcome r = run_profiles(c);
  ASSERT_EQ(r.profiles.size(), 1u);
  const ParameterProfile& prof = r.profiles[0];
  EXPECT_EQ(prof.parameter, 5);  // q + 0
  EXPECT_EQ(prof.lower_end, IntervalEnd::kCrossed);
  EXPECT_EQ(prof.upper_end, IntervalEnd::kCrossed);
  EXPECT_LT(prof.lower, 8.3);
  EXPECT_GT(prof.upper, 8.3);
  EXPECT_LT(prof.upper - prof.lower, 1e-3) << "determined by the data, while m_k alone is not";
  for (const ProfilePoint& pt : r.points) {
    ASSERT_FALSE(pt.status.failed()) << pt.status.text();
    EXPECT_NEAR(pt.theta[0] + pt.theta[1], pt.value, 1e-9 * pt.value) << "each point holds its value";
  }
  // The Hessian's interval: m_k + m_l lies in the range of SᵀS although S has rank 3 of 5.
  Eigen::MatrixXd H(5, 5);
  for (int i = 0; i < 25; ++i) H(i / 5, i % 5) = c.hessian[i];
  const IdentificationProblem p(s.config.problem);
  const double var =
      combination_variance(H, combination_gradient(p, c.combinations[0], p.alpha_from_theta(c.theta_hat)));
  ASSERT_TRUE(std::isfinite(var) && var > 0.0);
  const double half = std::sqrt(2.0 * r.threshold * var);
  EXPECT_NEAR(prof.upper - prof.lower, 2.0 * half, 0.05 * 2.0 * half) << "a quadratic profile: the two agree";
  // m_k alone leans on the null space: no finite Hessian interval.
  EXPECT_TRUE(std::isinf(
      combination_variance(H, combination_gradient(p, {"m_k", {1, 0, 0, 0, 0}}, p.alpha_from_theta(c.theta_hat)))));
}

TEST(Profiles, AHeldCombinationsGradientMatchesFiniteDifferences) {
  // The budworm's log-scale parameters: the chain rule through exp and the elimination.
  const spec::IdentifySpec s = load("identify_budworm_B.toml");
  const IdentificationProblem p(s.config.problem);
  auto integrator = p.make_workspace();
  const std::vector<double> w{2.0, 0.0, -1.0};  // 2a − γ held at its value at α = (0.6, 1.2e-3, 1.3)
  for (int pivot : {0, 2}) {
    identification::HeldCombination f(p, *integrator, w, pivot, 2 * 0.6 - 1.3);
    std::vector<double> v = f.to_unit(p.theta_from_alpha({0.6, 1.2e-3, 1.3}));
    std::vector<double> g(3);
    const double J = f.cost_gradient(v.data(), g.data());
    ASSERT_TRUE(std::isfinite(J));
    EXPECT_NEAR(J, f.cost(v.data()), 1e-12 * J);
    for (int j = 0; j < 3; ++j) {
      std::vector<double> a = v, b = v;
      const double h = 1e-6;
      a[j] += h;
      b[j] -= h;
      const double fd = (f.cost(a.data()) - f.cost(b.data())) / (2 * h);
      if (j == pivot) {
        EXPECT_EQ(g[j], 0.0) << "the eliminated parameter is no variable";
        EXPECT_EQ(fd, 0.0);
      } else {
        EXPECT_NEAR(g[j], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "pivot " << pivot << ", v_" << j;
      }
    }
    f.to_theta(v.data());
    const std::vector<double> alpha = p.alpha_from_theta(f.theta());
    EXPECT_NEAR(2 * alpha[0] - alpha[2], 2 * 0.6 - 1.3, 1e-12);
  }
}

}  // namespace
}  // namespace attain
