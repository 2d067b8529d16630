// Multi-start identification on the thesis's examples, where the answer is known:
// the robot's 2-dimensional set of equally good parameters, the budworm's case B.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>

#include "engine/errors.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"
#include "engine/problems/identification_problem.hpp"
#include "sweeps/identification/multistart.hpp"
#include "sweeps/identification/refined_estimate.hpp"
#include "support/identification_runs.hpp"
#include "support/trace_checks.hpp"

namespace attain {
namespace {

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

// Noise-free synthetic data at the spec's defaults: the multistart's best estimate is
// limited by the fit's integrator (rtol 1e-8), the refined one (rtol 1e-12) by the data:
// every identifiable quantity within 1e-8 of the truth. The budworm's three rates; the
// robot's three combinations (its masses alone are not determined).
TEST(RefinedEstimate, NoiseFreeDataGiveTheTruthToEightDigits) {
  const auto truth_of = [](const spec::IdentifySpec& s) {
    std::vector<double> t;
    for (const auto& e : s.config.problem.estimated) t.push_back(s.data.at(0).true_parameters[e.index]);
    return t;
  };
  const auto relative = [](double x, double truth) { return std::abs(x - truth) / std::abs(truth); };
  {
    spec::IdentifySpec s = load("identify_budworm_B.toml");
    s.config.threads = 2;
    const MultiStartOutcome o = run_multistart(s.config);
    const RefinedEstimate r = refine_best_estimate(s.config, o);
    ASSERT_TRUE(r.solved) << r.status.text() << r.skipped;
    EXPECT_EQ(r.rtol, 1e-12);
    EXPECT_LT(r.cost, r.cost_before);
    const std::vector<double> truth = truth_of(s);
    double best_error = 0.0;
    for (std::size_t j = 0; j < truth.size(); ++j) {
      EXPECT_LT(relative(r.alpha[j], truth[j]), 1e-8) << s.config.problem.estimated[j].name;
      best_error = std::max(best_error, relative(o.starts[o.best_start].alpha[j], truth[j]));
    }
    EXPECT_GT(best_error, 1e-7) << "the fit's own tolerance no longer limits it: this test no longer shows why";
    double moved = 0.0;
    for (std::size_t j = 0; j < truth.size(); ++j)
      moved = std::max(moved, relative(r.alpha[j], o.starts[o.best_start].alpha[j]));
    EXPECT_DOUBLE_EQ(r.largest_relative_change, moved);
  }
  {
    spec::IdentifySpec s = load("identify_cylindrical_robot.toml");
    s.config.threads = 2;
    const MultiStartOutcome o = run_multistart(s.config);
    const RefinedEstimate r = refine_best_estimate(s.config, o);
    ASSERT_TRUE(r.solved) << r.status.text() << r.skipped;
    const Eigen::Vector3d got = robot_combinations(r.alpha), want = robot_combinations(truth_of(s));
    for (int k = 0; k < 3; ++k) EXPECT_LT(relative(got[k], want[k]), 1e-8) << "combination " << k;
  }
  // Off, or no tighter than the fit: not solved, and saying why.
  spec::IdentifySpec s = load("identify_budworm_B.toml");
  s.config.starts = 4;
  const MultiStartOutcome o = run_multistart(s.config);
  s.config.refine_rtol = 0.0;
  EXPECT_EQ(refine_best_estimate(s.config, o).skipped, "refine_rtol = 0");
  s.config.refine_rtol = s.config.problem.cvodes.rtol;
  EXPECT_FALSE(refine_best_estimate(s.config, o).solved);
  s.config.refine_rtol = 2.0;
  EXPECT_THROW(s.config.validate(), InputError);
}

// The budworm study seen through observables (a ratio of states on a log10 scale, an index
// with its own scale and offset), its noise taken out: refined, every unknown — the rates,
// the two initial foliages and the index's calibration — within 1e-8 of the truth.
TEST(RefinedEstimate, ObservablesOfNoiseFreeDataGiveTheTruthToEightDigits) {
  std::ifstream in(std::string(ATTAIN_SOURCE_DIR) + "/specs/identify_budworm_observables.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&text](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  for (int e = 0; e < 2; ++e) replace("noise = [0.02, 0.01]", "");
  replace("model = \"gaussian\"", "model = \"least_squares\"");
  replace("sigma = [0.02, 0.01]", "");
  replace(", \"sigma.larvae\", \"sigma.greenness\"]", "]");
  replace(", 1e-3, 1e-3]", "]");
  replace(", 1.0, 1.0]\nscale", "]\nscale");
  replace(", \"log\", \"log\"]\n\n[multistart]", "]\n\n[multistart]");
  spec::IdentifySpec s = data::read_identify_study_text(
      std::string(ATTAIN_SOURCE_DIR) + "/specs/noise_free_observables.toml", text, ModelRegistry::builtin());
  ASSERT_EQ(s.config.problem.estimated.size(), 7U);
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  const RefinedEstimate r = refine_best_estimate(s.config, o);
  ASSERT_TRUE(r.solved) << r.status.text() << r.skipped;
  const std::vector<double> truth = {0.5, 1e-3, 1.0, 0.2, 0.6, 0.8, 0.1};
  for (std::size_t j = 0; j < truth.size(); ++j)
    EXPECT_LT(std::abs(r.alpha[j] - truth[j]) / truth[j], 1e-8) << s.config.problem.estimated[j].name;
}

// The data replaced by the fit's own integration at the spec's parameters (the
// truth): a zero-residual optimum, where SᵀS is the Hessian. (The spec's data,
// synthesised more tightly by another integrator, leave residuals at the fit
// tolerance's level, J* ≈ 1e-14.)
void fit_own_integration(spec::IdentifySpec& s) {
  IdentificationProblemData& d = s.config.problem;
  const auto workspace = IdentificationProblem(d).make_workspace();
  Experiment& x = d.experiments[0];
  const IntegrationStatus st = workspace->integrators[0]->integrate(d.parameters.data(), x.x0.data(), x.input, x.data.t,
                                                                    x.data.y.data(), nullptr);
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

// The config run on 1 and on 2 threads: every start's point, estimate, cost and trace, the
// optima, and a study's per-experiment singular values, the same bit for bit.
void expect_thread_count_independent(MultiStartConfig c) {
  c.threads = 1;
  const MultiStartOutcome one = run_multistart(c);
  c.threads = 2;
  const MultiStartOutcome two = run_multistart(c);
  ASSERT_EQ(one.starts.size(), two.starts.size());
  for (std::size_t i = 0; i < one.starts.size(); ++i) {
    EXPECT_EQ(one.starts[i].alpha0, two.starts[i].alpha0);
    EXPECT_EQ(one.starts[i].alpha, two.starts[i].alpha);
    EXPECT_EQ(one.starts[i].cost, two.starts[i].cost);
    testing::expect_same_trace(one.starts[i].trace, two.starts[i].trace, "start " + std::to_string(i));
  }
  EXPECT_EQ(one.optimum, two.optimum);
  ASSERT_EQ(one.experiment_identifiability.size(), two.experiment_identifiability.size());
  for (std::size_t e = 0; e < one.experiment_identifiability.size(); ++e)
    EXPECT_EQ(one.experiment_identifiability[e].singular_values, two.experiment_identifiability[e].singular_values);
}

TEST(MultiStart, ResultsDoNotDependOnTheThreadCount) {
  spec::IdentifySpec s = load("identify_budworm_B.toml");
  s.config.starts = 8;
  expect_thread_count_independent(s.config);
}

// The robot from two experiments (specs/identify_robot_two_experiments.toml): the radial
// one alone determines one combination (m_k + m_l), the torque one two, the design all
// three that the dynamics depend on; the refined estimate gives each to 1e-8 of the truth.
TEST(IdentificationStudy, TwoRobotExperimentsDetermineMoreThanEitherAlone) {
  spec::IdentifySpec s = load("identify_robot_two_experiments.toml");
  s.config.starts = 24;
  s.config.threads = 2;
  const MultiStartOutcome o = run_multistart(s.config);
  ASSERT_GE(o.best_start, 0);
  EXPECT_EQ(o.identifiability.rank, 3);
  ASSERT_EQ(o.experiment_identifiability.size(), 2u);
  EXPECT_EQ(o.experiment_identifiability[0].rank, 1);
  EXPECT_EQ(o.experiment_identifiability[1].rank, 2);
  EXPECT_NE(o.experiment_identifiability[0].summary.find("Determined combinations: 1·m_k + 1·m_l"), std::string::npos)
      << o.experiment_identifiability[0].summary;
  // The radial experiment alone leaves d0, M_z and M_c out of the fit altogether.
  for (const char* p : {"Does not change the fit at all: 1·d0", "Does not change the fit at all: 1·M_z"})
    EXPECT_NE(o.experiment_identifiability[0].summary.find(p), std::string::npos) << p;
  const RefinedEstimate r = refine_best_estimate(s.config, o);
  ASSERT_TRUE(r.solved) << r.status.text() << r.skipped;
  const Eigen::Vector3d got = robot_combinations(r.alpha), want = robot_combinations({3.7, 4.6, 0.37, 0.28, 0.09});
  for (int k = 0; k < 3; ++k) EXPECT_LT(std::abs(got[k] - want[k]) / want[k], 1e-8) << "combination " << k;
  // The same starts spread along the set the design leaves free (m_k against m_l).
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < o.starts.size(); ++i)
    if (o.optimum[i] == 0) {
      lo = std::min(lo, o.starts[i].alpha[0]);
      hi = std::max(hi, o.starts[i].alpha[0]);
    }
  EXPECT_GT(hi - lo, 1.0);
}

TEST(IdentificationStudy, ResultsDoNotDependOnTheThreadCount) {
  spec::IdentifySpec s = load("identify_robot_two_experiments.toml");
  s.config.starts = 6;
  expect_thread_count_independent(s.config);
  EXPECT_EQ(run_multistart(s.config).experiment_identifiability.size(), 2u);
}

}  // namespace
}  // namespace attain
