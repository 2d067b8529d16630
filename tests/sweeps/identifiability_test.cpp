// Grouping multi-start results into optima, and the identifiability analysis on
// a sensitivity matrix with a known null space: the cylindrical robot, whose
// dynamics depend on five parameters only through three combinations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "engine/errors.hpp"
#include "sweeps/identification/identifiability.hpp"

namespace attain {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool has_line(const std::string& text, const std::string& line) {
  for (const auto& l : lines_of(text))
    if (l == line) return true;
  return false;
}

Eigen::MatrixXd random_matrix(int rows, int cols, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i) m(i, j) = uniform(rng);
  return m;
}

// ---- the cylindrical robot --------------------------------------------------

// α = (m_k, m_l, d0, M_z, M_c); the dynamics see only c1 = m_k + m_l,
// c2 = m_l·d0, c3 = M_z + M_c + m_l·d0². C = ∂c/∂α at α*.
const std::vector<std::string> kRobotNames{"m_k", "m_l", "d0", "M_z", "M_c"};
const Eigen::VectorXd kRobotAlpha = (Eigen::VectorXd(5) << 3.7, 4.6, 0.37, 0.28, 0.09).finished();

Eigen::MatrixXd robot_combination_jacobian() {
  const double m_l = kRobotAlpha(1), d0 = kRobotAlpha(2);
  Eigen::MatrixXd C(3, 5);
  C << 1, 1, 0, 0, 0,    //
      0, d0, m_l, 0, 0,  //
      0, d0 * d0, 2 * m_l * d0, 1, 1;
  return C;
}

// Residual sensitivities S = G·C: the residuals depend on α only through c.
Eigen::MatrixXd robot_sensitivities() { return random_matrix(200, 3, 17) * robot_combination_jacobian(); }

TEST(AnalyseIdentifiability, CylindricalRobotDeterminesThreeCombinations) {
  const Eigen::MatrixXd C = robot_combination_jacobian();
  const IdentifiabilityReport r = analyse_identifiability(robot_sensitivities(), kRobotNames, {});

  EXPECT_EQ(r.rank, 3);
  ASSERT_EQ(r.singular_values.size(), 5u);
  for (std::size_t i = 1; i < r.singular_values.size(); ++i) EXPECT_LE(r.singular_values[i], r.singular_values[i - 1]);
  const double s_max = r.singular_values[0];
  EXPECT_GT(r.singular_values[2], 1e-4 * s_max);   // three large
  EXPECT_LT(r.singular_values[3], 1e-13 * s_max);  // two at rounding level
  EXPECT_LT(r.singular_values[4], 1e-13 * s_max);

  ASSERT_EQ(r.identifiable.rows(), 5);
  ASSERT_EQ(r.identifiable.cols(), 3);
  ASSERT_EQ(r.null_space.rows(), 5);
  ASSERT_EQ(r.null_space.cols(), 2);
  EXPECT_LT((C * r.null_space).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((r.null_space.transpose() * r.null_space - Eigen::MatrixXd::Identity(2, 2)).norm(), 1e-12);
  EXPECT_LT((r.identifiable.transpose() * r.null_space).norm(), 1e-12);

  // Trading M_z against M_c leaves the fit unchanged: (0,0,0,1,−1)/√2 is in the null space.
  const Eigen::VectorXd motor = (Eigen::VectorXd(5) << 0, 0, 0, 1, -1).finished() / std::sqrt(2.0);
  EXPECT_LT((r.null_space * (r.null_space.transpose() * motor) - motor).norm(), 1e-10);

  EXPECT_EQ(lines_of(r.summary)[0].rfind("The data determine 3 combinations of the 5 parameters (rank 3 of 5; "
                                         "singular values ",
                                         0),
            0u)
      << r.summary;
  EXPECT_TRUE(has_line(r.summary, "Determined alone: none")) << r.summary;
  EXPECT_TRUE(has_line(r.summary, "Not determined: m_k, m_l, d0, M_z, M_c")) << r.summary;
  EXPECT_TRUE(has_line(r.summary, "These move together without changing the fit: 1·M_z − 1·M_c")) << r.summary;
  // The other direction trades m_k against m_l (c1 fixed), d0 against m_l (c2
  // fixed) and one motor inertia against both (c3 fixed).
  int other = 0;
  for (const auto& line : lines_of(r.summary))
    if (line.rfind("These move together", 0) == 0 && line.find("m_k") != std::string::npos) {
      ++other;
      EXPECT_NE(line.find("1·m_k − 1·m_l"), std::string::npos) << line;
      EXPECT_NE(line.find("d0"), std::string::npos) << line;
    }
  EXPECT_EQ(other, 1) << r.summary;
  EXPECT_TRUE(r.spread.empty());
}

TEST(AnalyseIdentifiability, SpreadAcrossTheBestOptimumsStarts) {
  // Four estimates along the null space about α*: same fit, different parameters.
  const IdentifiabilityReport base = analyse_identifiability(robot_sensitivities(), kRobotNames, {});
  std::vector<std::vector<double>> estimates;
  for (const double t : {-0.02, 0.0, 0.01, 0.03}) {
    const Eigen::VectorXd a = kRobotAlpha + t * base.null_space.col(0) - 0.5 * t * base.null_space.col(1);
    estimates.emplace_back(a.data(), a.data() + a.size());
  }
  const IdentifiabilityReport r = analyse_identifiability(robot_sensitivities(), kRobotNames, estimates);
  ASSERT_EQ(r.spread.size(), 5u);
  ASSERT_EQ(r.relative_spread.size(), 5u);
  for (int j = 0; j < 5; ++j) {
    double lo = estimates[0][j], hi = lo;
    std::vector<double> column;
    for (const auto& e : estimates) {
      lo = std::min(lo, e[j]);
      hi = std::max(hi, e[j]);
      column.push_back(e[j]);
    }
    std::sort(column.begin(), column.end());
    const double median = 0.5 * (column[1] + column[2]);
    EXPECT_NEAR(r.spread[j], hi - lo, 1e-15);
    EXPECT_NEAR(r.relative_spread[j], (hi - lo) / std::abs(median), 1e-12);
  }
  EXPECT_NE(r.summary.find("Spread across the best optimum's 4 starts"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("  M_c: "), std::string::npos) << r.summary;
}

TEST(AnalyseIdentifiability, NamesAParameterDeterminedAlone) {
  // Residuals see a and b + c: a is determined, b and c only through their sum.
  Eigen::MatrixXd C(2, 3);
  C << 1, 0, 0,  //
      0, 1, 1;
  const IdentifiabilityReport r = analyse_identifiability(random_matrix(30, 2, 4) * C, {"a", "b", "c"}, {});
  EXPECT_EQ(r.rank, 2);
  EXPECT_TRUE(has_line(r.summary, "Determined alone: a")) << r.summary;
  EXPECT_TRUE(has_line(r.summary, "Not determined: b, c")) << r.summary;
  EXPECT_TRUE(has_line(r.summary, "These move together without changing the fit: 1·b − 1·c")) << r.summary;
  EXPECT_EQ(lines_of(r.summary)[0].rfind("The data determine 2 combinations of the 3 parameters (rank 2 of 3; ", 0), 0u)
      << r.summary;
}

TEST(AnalyseIdentifiability, FullyIdentifiable) {
  const IdentifiabilityReport r = analyse_identifiability(random_matrix(50, 4, 8), {"a", "b", "c", "d"}, {});
  EXPECT_EQ(r.rank, 4);
  EXPECT_EQ(r.identifiable.cols(), 4);
  EXPECT_EQ(r.null_space.rows(), 4);
  EXPECT_EQ(r.null_space.cols(), 0);
  EXPECT_EQ(lines_of(r.summary)[0].rfind("The data determine all 4 parameters (rank 4 of 4; ", 0), 0u) << r.summary;
  EXPECT_NE(r.summary.find("Fully identifiable"), std::string::npos) << r.summary;
  EXPECT_EQ(r.summary.find("Not determined"), std::string::npos) << r.summary;
}

TEST(AnalyseIdentifiability, FullRankButAParameterWandersIsWeaklyDetermined) {
  // c's column is 1e-7 of the others: above the rank tolerance, yet the starts
  // at the best optimum disagree on c by 50 % while a and b agree.
  Eigen::MatrixXd S = random_matrix(50, 3, 5);
  S.col(2) *= 1e-7;
  const std::vector<std::vector<double>> estimates{{1.0, 2.0, 0.8}, {1.0, 2.0, 1.2}, {1.0, 2.0, 1.0}};
  const IdentifiabilityReport r = analyse_identifiability(S, {"a", "b", "c"}, estimates);
  EXPECT_EQ(r.rank, 3);
  EXPECT_EQ(r.weakly_determined, (std::vector<std::string>{"c"}));
  EXPECT_EQ(r.summary.find("Fully identifiable"), std::string::npos) << r.summary;
  EXPECT_NE(r.summary.find("Weakly determined: c (40 %)"), std::string::npos) << r.summary;
  // The same starts agreeing on c: fully identifiable after all.
  const IdentifiabilityReport agreed =
      analyse_identifiability(S, {"a", "b", "c"}, {{1.0, 2.0, 1.0}, {1.0, 2.0, 1.0 + 1e-6}});
  EXPECT_TRUE(agreed.weakly_determined.empty());
  EXPECT_NE(agreed.summary.find("Fully identifiable"), std::string::npos) << agreed.summary;
}

TEST(AnalyseIdentifiability, ZeroSensitivitiesDetermineNothing) {
  const IdentifiabilityReport r = analyse_identifiability(Eigen::MatrixXd::Zero(10, 3), {"a", "b", "c"}, {});
  EXPECT_EQ(r.rank, 0);
  EXPECT_EQ(r.identifiable.rows(), 3);
  EXPECT_EQ(r.identifiable.cols(), 0);
  EXPECT_EQ(r.null_space.cols(), 3);
  EXPECT_LT((r.null_space.transpose() * r.null_space - Eigen::MatrixXd::Identity(3, 3)).norm(), 1e-14);
  EXPECT_EQ(lines_of(r.summary)[0].rfind("The data determine none of the 3 parameters (rank 0 of 3; ", 0), 0u)
      << r.summary;
  EXPECT_TRUE(has_line(r.summary, "Not determined: a, b, c")) << r.summary;
  for (const std::string name : {"a", "b", "c"})
    EXPECT_TRUE(has_line(r.summary, "Does not change the fit at all: 1·" + name)) << r.summary;
}

TEST(AnalyseIdentifiability, OneParameter) {
  const IdentifiabilityReport determined =
      analyse_identifiability(Eigen::MatrixXd::Constant(5, 1, 2.0), {"k"}, {{1.0}, {1.5}});
  EXPECT_EQ(determined.rank, 1);
  EXPECT_EQ(determined.null_space.cols(), 0);
  EXPECT_EQ(lines_of(determined.summary)[0].rfind("The data determine the parameter (rank 1 of 1; ", 0), 0u)
      << determined.summary;
  ASSERT_EQ(determined.spread.size(), 1u);
  EXPECT_DOUBLE_EQ(determined.spread[0], 0.5);
  EXPECT_DOUBLE_EQ(determined.relative_spread[0], 0.5 / 1.25);

  const IdentifiabilityReport blind = analyse_identifiability(Eigen::MatrixXd::Zero(5, 1), {"k"}, {});
  EXPECT_EQ(blind.rank, 0);
  EXPECT_EQ(blind.null_space.cols(), 1);
  EXPECT_EQ(lines_of(blind.summary)[0].rfind("The data determine none of the 1 parameter (", 0), 0u) << blind.summary;
  EXPECT_TRUE(has_line(blind.summary, "Does not change the fit at all: 1·k")) << blind.summary;
}

TEST(AnalyseIdentifiability, RejectsBadInput) {
  const Eigen::MatrixXd S = random_matrix(10, 2, 1);
  EXPECT_THROW(analyse_identifiability(S, {"a"}, {}), InputError);
  EXPECT_THROW(analyse_identifiability(S, {"a", "b"}, {{1.0}}), InputError);
  EXPECT_THROW(analyse_identifiability(S, {"a", "b"}, {}, -1.0), InputError);
  Eigen::MatrixXd bad = S;
  bad(3, 1) = kNaN;
  EXPECT_THROW(analyse_identifiability(bad, {"a", "b"}, {}), InputError);
  EXPECT_THROW(analyse_identifiability(Eigen::MatrixXd(4, 0), {}, {}), InputError);
}

// ---- grouping starts into optima --------------------------------------------

TEST(GroupOptima, TwoClustersOfCost) {
  const std::vector<double> costs{3e-3, 1e-12, 1.0000001e-12, 3.0000001e-3, 1e-12 * (1 + 1e-9)};
  const std::vector<std::vector<double>> estimates{
      {1.0, 2.0}, {0.5, 0.5}, {0.5, 0.5000001}, {1.0, 2.0000001}, {0.5000001, 0.5}};
  EXPECT_EQ(group_optima(costs, estimates, 1e-3, 1e-20, 1e-3), (std::vector<int>{1, 0, 0, 1, 0}));
  EXPECT_EQ(group_optima(costs, estimates, 1e-3, 1e-20, 1e-3, false), (std::vector<int>{1, 0, 0, 1, 0}));
}

TEST(GroupOptima, FailedStartsGetMinusOne) {
  const std::vector<double> costs{kNaN, 2.0, kInf, 1.0, -kInf};
  const std::vector<std::vector<double>> estimates{{}, {1.0}, {7.0, 7.0}, {0.0}, {}};  // failed: not read
  EXPECT_EQ(group_optima(costs, estimates, 1e-6, 1e-12, 0.1), (std::vector<int>{-1, 1, -1, 0, -1}));
  EXPECT_EQ(group_optima({kNaN, kNaN}, {{}, {}}, 1e-6, 1e-12, 0.1), (std::vector<int>{-1, -1}));
  EXPECT_TRUE(group_optima({}, {}, 1e-6, 1e-12, 0.1).empty());
}

TEST(GroupOptima, CostTiesAreBrokenByStartIndex) {
  // Equal costs far apart, no cost-only merge: each opens its own optimum, in start order.
  const std::vector<double> costs{2.0, 1.0, 1.0, 1.0};
  const std::vector<std::vector<double>> estimates{{0.0}, {10.0}, {20.0}, {30.0}};
  EXPECT_EQ(group_optima(costs, estimates, 1e-9, 1e-12, 0.5, false), (std::vector<int>{3, 0, 1, 2}));
}

TEST(GroupOptima, EqualBestCostMergesWhateverTheDistance) {
  // Starts 0, 2, 4 fit equally well at different parameters (a non-identifiable
  // set); starts 1 and 3 share a worse cost, far apart.
  const std::vector<double> costs{1e-10, 5.0, 1.00000001e-10, 5.0, 0.99999999e-10};
  const std::vector<std::vector<double>> estimates{{0.0, 0.0}, {1.0, 1.0}, {3.0, -1.0}, {9.0, 9.0}, {-2.0, 4.0}};
  // Merged: the equally good starts are optimum 0; the worse ones still need to be close.
  EXPECT_EQ(group_optima(costs, estimates, 1e-6, 1e-12, 0.1), (std::vector<int>{0, 1, 0, 2, 0}));
  // Not merged: distance separates them (start 4 has the lowest cost, so it leads).
  EXPECT_EQ(group_optima(costs, estimates, 1e-6, 1e-12, 0.1, false), (std::vector<int>{1, 3, 2, 4, 0}));
  // Close enough in parameters: one optimum either way.
  EXPECT_EQ(group_optima(costs, estimates, 1e-6, 1e-12, 100.0, false), (std::vector<int>{0, 1, 0, 1, 0}));
}

TEST(GroupOptima, CostFloorMakesTinyCostsEqual) {
  // Relative to costs near zero every difference is huge; the floor makes them one optimum.
  const std::vector<double> costs{1e-25, 3e-24, 0.0};
  const std::vector<std::vector<double>> estimates{{1.0}, {1.0}, {1.0}};
  EXPECT_EQ(group_optima(costs, estimates, 1e-6, 0.0, 1.0), (std::vector<int>{1, 2, 0}));
  EXPECT_EQ(group_optima(costs, estimates, 1e-6, 1e-12, 1.0), (std::vector<int>{0, 0, 0}));
}

TEST(GroupOptima, RejectsBadInput) {
  EXPECT_THROW(group_optima({1.0, 2.0}, {{1.0}}, 1e-6, 1e-12, 0.1), InputError);
  EXPECT_THROW(group_optima({1.0, 2.0}, {{1.0}, {1.0, 2.0}}, 1e-6, 1e-12, 0.1), InputError);
  EXPECT_THROW(group_optima({1.0}, {{1.0}}, -1e-6, 1e-12, 0.1), InputError);
  EXPECT_THROW(group_optima({1.0}, {{1.0}}, 1e-6, kNaN, 0.1), InputError);
  EXPECT_THROW(group_optima({1.0}, {{1.0}}, 1e-6, 1e-12, -0.1), InputError);
}

}  // namespace
}  // namespace attain
