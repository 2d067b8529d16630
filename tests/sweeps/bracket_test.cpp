// The k-section and bracket arithmetic on plain (τ, φ, reached) data: nothing
// here solves a terminal problem.
#include <gtest/gtest.h>

#include <cmath>

#include "sweeps/time_sweep/bracket.hpp"

namespace attain::bracket {
namespace {

TEST(Bracket, GridEndsExactlyAtTauMax) {
  const auto t = grid_taus(0.5, 3.0, 6);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_EQ(t.front(), 0.5);
  EXPECT_EQ(t.back(), 3.0);  // exactly, not 0.5 + 5 · 0.5 in floating point
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], 0.5, 1e-15);
}

TEST(Bracket, FirstReachedIsTheFirstGridIndexThatReached) {
  const std::vector<TauPoint> p{{1.0, 0.5, false}, {2.0, 0.1, false}, {3.0, 0.0, true}, {4.0, 0.0, true}};
  EXPECT_EQ(first_reached(p, {0, 1, 2, 3}), 2);
  EXPECT_EQ(first_reached(p, {3, 2}), 0);  // by grid position, not by point index
  EXPECT_EQ(first_reached(p, {0, 1}), -1);
}

TEST(Bracket, UniformPointsSplitTheBracketIntoEqualParts) {
  const TauPoint a{1.0, 0.3, false}, b{2.0, 0.0, true};
  const auto t = ksection_points(a, nullptr, b, true, 4, 1e-4);  // no prev: uniform even when guided
  ASSERT_EQ(t.size(), 4u);
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(t[j], 1.0 + 0.2 * (j + 1), 1e-15);
}

TEST(Bracket, GuidedPointsClusterAroundTheSecantEstimate) {
  // φ falls linearly by 0.1 per unit τ: from φ(a) = 0.3 at τ = 1 it crosses tol = 0.1 at τ = 3.
  const TauPoint prev{0.0, 0.4, false}, a{1.0, 0.3, false}, b{5.0, 0.0, true};
  const auto t = ksection_points(a, &prev, b, true, 3, 0.1);
  ASSERT_EQ(t.size(), 3u);
  const double h = (b.tau - a.tau) / 4 / kGuidedShrink;  // kGuidedShrink times closer than uniform
  EXPECT_NEAR(t[1], 3.0, 1e-12);                         // centred on the estimate
  EXPECT_NEAR(t[0], 3.0 - h, 1e-12);
  EXPECT_NEAR(t[2], 3.0 + h, 1e-12);
  // Unguided (after a round that missed), the same bracket is split uniformly.
  const auto u = ksection_points(a, &prev, b, false, 3, 0.1);
  EXPECT_NEAR(u[0], 2.0, 1e-12);
}

TEST(Bracket, GuidedPointsStayInsideTheBracket) {
  // An estimate beyond b is clamped so that every point is still strictly inside (a, b).
  const TauPoint prev{0.0, 0.31, false}, a{1.0, 0.3, false}, b{1.1, 0.0, true};
  for (double tau : ksection_points(a, &prev, b, true, 4, 1e-4)) {
    EXPECT_GT(tau, a.tau);
    EXPECT_LT(tau, b.tau);
  }
}

TEST(Bracket, NoSecantWhenPhiDoesNotFallTowardsA) {
  // prev above a in τ, or φ(prev) ≤ φ(a): no secant; uniform.
  const TauPoint a{1.0, 0.3, false}, b{2.0, 0.0, true};
  const TauPoint rising{0.5, 0.2, false};
  const auto t = ksection_points(a, &rising, b, true, 1, 1e-4);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(t[0], 1.5, 1e-15);
}

TEST(Bracket, NarrowMovesBothEndsToTheFirstCrossing) {
  // Binary fractions, so that the width test is exact.
  std::vector<TauPoint> p{{0.0, 0.3, false},
                          {1.0, 0.0, true},  // a = 0, b = 1
                          {0.25, 0.2, false},
                          {0.5, 0.1, false},
                          {0.75, 0.0, true}};
  Bracket br{0, 1, -1};
  EXPECT_TRUE(narrow(p, {2, 3, 4}, br, 3));  // width 1 → 0.25 = 1/(3 + 1): narrowed as a round should
  EXPECT_EQ(br.a, 3);
  EXPECT_EQ(br.b, 4);
  EXPECT_EQ(br.prev, 2);  // the unreached point before the new a, for the next secant
  // A point that reaches stops the scan: later ones in the round do not move b.
  std::vector<TauPoint> q{{0.0, 0.3, false}, {1.0, 0.0, true}, {0.25, 0.0, true}, {0.5, 0.2, false}};
  Bracket br2{0, 1, -1};
  EXPECT_TRUE(narrow(q, {2, 3}, br2, 3));
  EXPECT_EQ(br2.a, 0);
  EXPECT_EQ(br2.b, 2);
}

TEST(Bracket, NarrowReportsARoundThatMissedTheCrossing) {
  // Every point of the round is unreached: a moves to the last, b stays; the bracket
  // is still wider than 1/(p + 1) of what it was, so the next round goes uniform.
  std::vector<TauPoint> p{{1.0, 0.3, false}, {2.0, 0.0, true}, {1.1, 0.25, false}, {1.2, 0.2, false}};
  Bracket br{0, 1, -1};
  EXPECT_FALSE(narrow(p, {2, 3}, br, 2));
  EXPECT_EQ(br.a, 3);
  EXPECT_EQ(br.b, 1);
  EXPECT_EQ(br.prev, 2);
}

TEST(Bracket, NearerPrefersLowerPhiThenLowerTauAndNeverAFailure) {
  const TauPoint best{2.0, 0.1, false};
  EXPECT_TRUE(nearer({3.0, 0.05, false}, best));
  EXPECT_FALSE(nearer({1.0, 0.2, false}, best));
  EXPECT_TRUE(nearer({1.5, 0.1, false}, best));  // a tie goes to the lower τ
  EXPECT_FALSE(nearer({2.5, 0.1, false}, best));
  EXPECT_FALSE(nearer({1.0, 0.0, false, true}, best));  // failed
}

TEST(Bracket, MinimumWindowRoundsAndShrinking) {
  const MinimumWindow w{1.0, 2.0};
  const auto first = minimum_round_taus(w, 3, true);  // both ends and 3 inner points
  ASSERT_EQ(first.size(), 5u);
  EXPECT_EQ(first.front(), 1.0);
  EXPECT_EQ(first.back(), 2.0);
  const auto later = minimum_round_taus(w, 3, false);
  ASSERT_EQ(later.size(), 3u);
  EXPECT_NEAR(later[0], 1.25, 1e-15);
  // One round's spacing either side of the best τ, clipped to [tau_min, tau_max].
  const MinimumWindow next = shrink_window(w, 1.75, 3, 0.0, 10.0);
  EXPECT_NEAR(next.lo, 1.5, 1e-15);
  EXPECT_NEAR(next.hi, 2.0, 1e-15);
  const MinimumWindow clipped = shrink_window(w, 1.0, 3, 0.9, 10.0);
  EXPECT_EQ(clipped.lo, 0.9);
}

TEST(Bracket, RepeatedKSectionConvergesToAKnownCrossing) {
  // φ(τ) = max(0, 2 − τ) with tol 1e-3: the first τ with φ ≤ tol is 1.999. The
  // rounds of the grid strategy (guided, uniform after a miss) must bracket it to
  // 1e-6 within a handful of rounds of 4 points.
  const double tol = 1e-3, target = 2.0 - tol;
  auto point = [&](double tau) { return TauPoint{tau, std::max(0.0, 2.0 - tau), std::max(0.0, 2.0 - tau) <= tol}; };
  std::vector<TauPoint> p{point(1.0), point(1.5), point(2.5)};
  Bracket br{1, 2, 0};
  bool guided = true;
  int rounds = 0;
  while (p[br.b].tau - p[br.a].tau > 1e-6 && rounds < 50) {
    std::vector<int> round;
    for (double tau : ksection_points(p[br.a], br.prev >= 0 ? &p[br.prev] : nullptr, p[br.b], guided, 4, tol)) {
      round.push_back(static_cast<int>(p.size()));
      p.push_back(point(tau));
    }
    guided = narrow(p, round, br, 4);
    ++rounds;
  }
  EXPECT_LT(rounds, 12);
  EXPECT_GT(p[br.a].tau, target - 1e-6);
  EXPECT_LE(p[br.a].tau, target + 1e-12);  // φ = 2 − τ is rounded at the crossing
  EXPECT_GE(p[br.b].tau, target - 1e-12);
  EXPECT_FALSE(p[br.a].reached);
  EXPECT_TRUE(p[br.b].reached);
}

}  // namespace
}  // namespace attain::bracket
