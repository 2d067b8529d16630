// Multi-start identification on the thesis's examples, where the answer is known:
// the robot's 2-dimensional set of equally good parameters, the budworm's case B.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>

#include "engine/errors.hpp"
#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"
#include "engine/problems/identification_problem.hpp"
#include "sweeps/identification/multistart.hpp"
#include "support/trace_checks.hpp"

namespace attain {
namespace {

spec::IdentifySpec load(const std::string& name) {
  return spec::read_identify_spec(std::string(ATTAIN_SOURCE_DIR) + "/specs/" + name, ModelRegistry::builtin());
}

// The combinations eq. 3.1 depends on: m_k + m_l, m_l·d0, M_z + M_c + m_l·d0².
Eigen::Matrix<double, 3, 5> robot_combination_gradients(const std::vector<double>& a) {
  const double ml = a[1], d0 = a[2];
  Eigen::Matrix<double, 3, 5> C;
  C << 1, 1, 0, 0, 0,   //
      0, d0, ml, 0, 0,  //
      0, d0 * d0, 2 * ml * d0, 1, 1;
  return C;
}

Eigen::Vector3d robot_combinations(const std::vector<double>& a) {
  return {a[0] + a[1], a[1] * a[2], a[3] + a[4] + a[1] * a[2] * a[2]};
}

TEST(MultiStart, CylindricalRobotHasATwoDimensionalSetOfEquallyGoodParameters) {
  spec::IdentifySpec s = load("identify_cylindrical_robot.toml");
  s.config.starts = 24;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  int good = 0;
  for (const auto& r : o.starts) good += !r.status.failed() && r.cost < 1e-10;
  EXPECT_GE(good, 22) << "starts reaching J < 1e-10";
  // The engine finds the rank by itself …
  EXPECT_EQ(o.identifiability.rank, 3);
  ASSERT_EQ(o.identifiability.null_space.cols(), 2);
  // … and its null space is orthogonal to the gradients of the three combinations.
  const auto C = robot_combination_gradients(o.starts[o.best_start].alpha);
  EXPECT_LT((C * o.identifiability.null_space).cwiseAbs().maxCoeff(), 1e-6);
  // Every start at the best optimum has the true combinations, though the parameters differ.
  const Eigen::Vector3d truth = robot_combinations({3.7, 4.6, 0.37, 0.28, 0.09});
  double spread_m_k = 0.0;
  for (std::size_t i = 0; i < o.starts.size(); ++i) {
    if (o.optimum[i] != 0) continue;
    EXPECT_LT((robot_combinations(o.starts[i].alpha) - truth).norm(), 1e-4) << "start " << i;
    spread_m_k = std::max(spread_m_k, std::abs(o.starts[i].alpha[0] - 3.7));
  }
  EXPECT_GT(spread_m_k, 0.5) << "the starts should spread over the set, not all find the truth";
}

TEST(MultiStart, TheThesisTable41EndPointsLieOnTheSet) {
  // Table 4.1 (a)-(c): m_k, m_l, d0, M_z, M_c at the last iteration.
  const Eigen::Vector3d truth = robot_combinations({3.7, 4.6, 0.37, 0.28, 0.09});
  const std::vector<std::vector<double>> table{{3.885, 4.414, 0.3855, 0.1888, 0.1517},
                                               {2.614, 5.686, 0.2993, 0.3951, 0.09513},
                                               {4.592, 3.708, 0.4590, 0.1657, 0.0527}};
  for (std::size_t r = 0; r < table.size(); ++r) {
    const Eigen::Vector3d c = robot_combinations(table[r]);
    // To the four digits the thesis prints (relative rounding ≤ 2.5e-4 per combination).
    for (int k = 0; k < 3; ++k) {
      // Row (a) misses M_z + M_c + m_l·d0² by 0.33 %: its printed M_z or M_c is off
      // (a misprint, or the run had not converged); see docs/thesis-comparison.md.
      const double tolerance = (r == 0 && k == 2) ? 4e-3 : 2.5e-4;
      EXPECT_NEAR(c[k] / truth[k], 1.0, tolerance) << "row " << r << ", combination " << k;
    }
  }
}

TEST(MultiStart, BudwormCaseBIsRecoveredToTheThesisPrecision) {
  spec::IdentifySpec s = load("identify_budworm_B.toml");
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  const auto& a = o.starts[o.best_start].alpha;  // a, beta, gamma
  EXPECT_NEAR(a[0], 0.5, 0.5e-5);                // the thesis: .50001
  EXPECT_NEAR(a[1], 1e-3, 1e-3 * 1e-4);
  EXPECT_NEAR(a[2], 1.0, 3e-5);  // the thesis: 1.00003
  EXPECT_EQ(o.identifiability.rank, 3);
}

// J, and ∇J = Sᵀr, at θ, from the problem itself.
double cost_at(const IdentificationProblem& p, const std::vector<double>& theta, std::vector<double>* grad = nullptr) {
  auto integrator = p.make_integrator();
  const int R = p.num_residuals(), q = p.num_parameters();
  std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
  const double J = p.residuals(theta.data(), r.data(), grad ? S.data() : nullptr, *integrator);
  if (grad != nullptr) {
    grad->assign(q, 0.0);
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < q; ++j) (*grad)[j] += S[static_cast<std::size_t>(i) * q + j] * r[i];
  }
  return J;
}

// The data replaced by the fit's own integration at the spec's parameters (the
// truth): a zero-residual optimum, where SᵀS is the Hessian. (The spec's data,
// synthesised more tightly by another integrator, leave residuals at the fit
// tolerance's level, J* ≈ 1e-14.)
void fit_own_integration(spec::IdentifySpec& s) {
  IdentificationProblemData& d = s.config.problem;
  const auto integrator = IdentificationProblem(d).make_integrator();
  const IntegrationStatus st =
      integrator->integrate(d.parameters.data(), d.x0.data(), d.input, d.data.t, d.data.y.data(), nullptr);
  ASSERT_TRUE(st.ok) << st.message;
}

TEST(MultiStart, EachStartsCost0GradientAndHessianAgreeWithFiniteDifferences) {
  int gradients_checked = 0, hessians_checked = 0;
  for (const int iterations : {2, 3000}) {  // stopped early (∇J ≠ 0), and at the optimum
    spec::IdentifySpec s = load("identify_budworm_B.toml");
    fit_own_integration(s);
    s.config.starts = 3;
    s.config.threads = 2;
    s.config.optimizer.max_iterations = iterations;
    const MultiStartOutcome o = run_multistart(s.config);
    const IdentificationProblem p(s.config.problem);
    const int q = p.num_parameters();
    for (const StartResult& r : o.starts) {
      ASSERT_FALSE(r.status.failed()) << r.status.text();
      EXPECT_NEAR(r.cost0, cost_at(p, p.theta_from_alpha(r.alpha0)), 1e-12 * std::max(1.0, r.cost0));
      const std::vector<double> theta = p.theta_from_alpha(r.alpha);
      ASSERT_EQ(r.gradient.size(), static_cast<std::size_t>(q));
      ASSERT_EQ(r.hessian.size(), static_cast<std::size_t>(q * q));
      for (int j = 0; j < q; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(theta[j]));
        std::vector<double> up = theta, down = theta;
        up[j] += h;
        down[j] -= h;
        // Stopped early, ∇J is far above the differences' error (at the optimum it is
        // below it: there the Hessian is checked instead).
        if (iterations == 2) {
          const double fd = (cost_at(p, up) - cost_at(p, down)) / (2 * h);
          EXPECT_NEAR(r.gradient[j], fd, 1e-4 * std::max(std::abs(fd), std::abs(r.gradient[j])))
              << "start " << r.id << " dJ/dtheta_" << j;
          gradients_checked += std::abs(fd) > 1e-6 ? 1 : 0;
        }
        // At the optimum of noise-free data r = 0, where SᵀS is the Hessian itself:
        // its column j against central differences of ∇J.
        if (iterations == 3000 && r.cost < 1e-16) {
          std::vector<double> gu, gd;
          cost_at(p, up, &gu);
          cost_at(p, down, &gd);
          for (int k = 0; k < q; ++k) {
            const double H = (gu[k] - gd[k]) / (2 * h), stored = r.hessian[static_cast<std::size_t>(k) * q + j];
            EXPECT_NEAR(stored, H, 1e-4 * std::max(std::abs(H), std::abs(stored)) + 1e-10)
                << "start " << r.id << " H[" << k << "][" << j << "]";
          }
          ++hessians_checked;
        }
      }
    }
  }
  EXPECT_GE(gradients_checked, 6) << "gradients well above the differences' error";
  EXPECT_GE(hessians_checked, 6) << "Hessian columns at zero-residual optima";
}

TEST(MultiStart, BudwormCaseADeterminesCOverDButNotCAndD) {
  // c·x1²/(d·x3² + x1²) ≈ (c/d)·x1²/x3² while d·x3² ≫ x1²: the data pin down c/d
  // (true 0.105), and c and d only weakly. The other six parameters are recovered.
  spec::IdentifySpec s = load("identify_budworm_A.toml");
  s.config.starts = 16;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  EXPECT_LT(o.best_cost, 1e-10);
  EXPECT_EQ(o.identifiability.weakly_determined, (std::vector<std::string>{"c", "d"}));
  const auto& best = o.starts[o.best_start].alpha;
  const std::vector<double> truth{0.5, 300, 10.5, 100, 1, 1e-3, 1, 3e4};
  for (int j : {0, 4, 5, 6, 7}) EXPECT_NEAR(best[j] / truth[j], 1.0, 1e-5) << "parameter " << j;
  EXPECT_NEAR(best[2] / best[3], 0.105, 0.02);
}

TEST(MultiStart, TwoLinkArmDeterminesThreeCombinationsAndRejectsUnphysicalStarts) {
  // Eq. 3.5 depends on the 8 parameters only through M2, M3, M4; a start whose mass
  // matrix is not positive definite (M3² cos² x3 ≥ M2·M4) is outside the model and
  // must fail with that reason, not settle in an unphysical "optimum".
  spec::IdentifySpec s = load("identify_two_link_arm.toml");
  s.config.starts = 16;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  EXPECT_LT(o.best_cost, 1e-10);
  EXPECT_EQ(o.identifiability.rank, 3);
  int failed = 0;
  for (const auto& r : o.starts) {
    if (r.status.failed()) {
      ++failed;
      EXPECT_NE(r.status.message.find("outside the model's domain"), std::string::npos) << r.status.text();
      continue;
    }
    const auto& a = r.alpha;  // L1, L2, ds, ms, mh, Mf, Ms, Mh
    const double M2 = a[5] + a[0] * a[0] * (a[3] + a[4]), M3 = a[0] * (a[2] * a[3] + a[1] * a[4]);
    const double M4 = a[6] + a[1] * a[1] * a[4] + a[7];
    EXPECT_GT(M2 * M4 - M3 * M3, 0.0) << "start " << r.id << " ended with a singular mass matrix";
  }
  EXPECT_GT(failed, 0) << "the Sobol box holds unphysical points; none was drawn";
}

TEST(MultiStart, EqualBoundsHoldAParameterFixed) {
  spec::IdentifySpec s = load("identify_budworm_B.toml");
  s.config.starts = 4;
  s.config.problem.estimated[2].lower = s.config.problem.estimated[2].upper = 1.0;  // gamma
  const MultiStartOutcome o = run_multistart(s.config);
  for (const auto& r : o.starts) {
    EXPECT_EQ(r.alpha0[2], 1.0);
    EXPECT_EQ(r.alpha[2], 1.0);
  }
}

TEST(MultiStart, AStopRequestEndsTheRunWithRunStopped) {
  spec::IdentifySpec s = load("identify_budworm_B.toml");
  s.config.starts = 12;
  s.config.threads = 2;
  std::atomic<int> seen{0};
  EXPECT_THROW(run_multistart(
                   s.config, [&seen](const StartResult&) { ++seen; }, nullptr, [&seen] { return seen.load() >= 2; }),
               RunStopped);
  EXPECT_GE(seen.load(), 2);
  EXPECT_LT(seen.load(), 12);
}

// Dormand–Prince against the spec's CVODES on every shipped identification, from the
// same starts: the same starts fail, the same optima, the same best cost — to the
// level the tolerances allow where the data are noise-free (the data are synthesised
// by CVODES, so the spec's own integrator fits them to rounding and Dormand–Prince to
// its error at rtol 1e-8: J* about 1e-12 instead of 1e-26), to 1e-6 where they are noisy.
TEST(MultiStart, DormandPrinceFindsWhatCvodesFindsOnEveryShippedSpec) {
  for (const char* name : {"identify_budworm_A.toml", "identify_budworm_B.toml", "identify_budworm_B_noise.toml",
                           "identify_cylindrical_robot.toml", "identify_two_link_arm.toml"}) {
    SCOPED_TRACE(name);
    spec::IdentifySpec s = load(name);
    s.config.starts = std::min(s.config.starts, 12);
    s.config.threads = 2;
    const MultiStartOutcome cv = run_multistart(s.config);
    s.config.problem.cvodes.dopri5 = true;
    const MultiStartOutcome d5 = run_multistart(s.config);
    ASSERT_EQ(cv.starts.size(), d5.starts.size());
    int failed_cv = 0, failed_d5 = 0;
    for (std::size_t i = 0; i < cv.starts.size(); ++i) {
      failed_cv += cv.starts[i].status.failed();
      failed_d5 += d5.starts[i].status.failed();
    }
    EXPECT_EQ(failed_d5, failed_cv);
    EXPECT_EQ(d5.starts_at_best, cv.starts_at_best);
    EXPECT_EQ(d5.optima, cv.optima);
    ASSERT_GE(cv.best_start, 0);
    if (cv.best_cost < 1e-10) {
      EXPECT_LT(d5.best_cost, 1e-10) << "noise-free: at the tolerance's level";
    } else {
      EXPECT_NEAR(d5.best_cost, cv.best_cost, 1e-6 * cv.best_cost);
    }
  }
}

TEST(MultiStart, ResultsDoNotDependOnTheThreadCount) {
  spec::IdentifySpec s = load("identify_budworm_B.toml");
  s.config.starts = 8;
  s.config.threads = 1;
  const MultiStartOutcome one = run_multistart(s.config);
  s.config.threads = 2;
  const MultiStartOutcome two = run_multistart(s.config);
  ASSERT_EQ(one.starts.size(), two.starts.size());
  for (std::size_t i = 0; i < one.starts.size(); ++i) {
    EXPECT_EQ(one.starts[i].alpha0, two.starts[i].alpha0);
    EXPECT_EQ(one.starts[i].alpha, two.starts[i].alpha);
    EXPECT_EQ(one.starts[i].cost, two.starts[i].cost);
    testing::expect_same_trace(one.starts[i].trace, two.starts[i].trace, "start " + std::to_string(i));
  }
  EXPECT_EQ(one.optimum, two.optimum);
}

}  // namespace
}  // namespace attain

namespace attain {
namespace {

// The budworm's case B with noise of known σ, read as a Gaussian likelihood.
spec::IdentifySpec noisy_budworm(const std::string& noise_table, const std::string& data_extra = "") {
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_B.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("weights = [1e-4, 1.0, 1e-4]\n"), 28, "noise = [100.0, 0.01, 30.0]\nseed = 7\n" + data_extra);
  text += noise_table;
  const std::string path = ::testing::TempDir() + "/noisy_budworm.toml";
  std::ofstream(path) << text;
  return spec::read_identify_spec(path, ModelRegistry::builtin());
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
           Case{"[noise]\nmodel = \"gauss\"\n", "", "\"least_squares\" or \"gaussian\""},
           Case{"[noise]\nsigma = [1.0, 1.0, 1.0]\n", "", "only a Gaussian noise model has a sigma"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [1.0, 1.0, 1.0]\n", "weights = [1e-4, 1.0, 1e-4]\n",
                "weights[0]: 1e-04: with Gaussian noise the weights only say which states are observed"},
           Case{"[noise]\nmodel = \"gaussian\"\nsigma = [1.0, 1.0, 1.0]\n", "form = \"integral\"\n",
                "form = \"sum\" with Gaussian noise"},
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

#include "sweeps/identification/held_combination.hpp"
#include "sweeps/identification/profile.hpp"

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
  auto integrator = p.make_integrator();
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
