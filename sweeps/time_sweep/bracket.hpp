// The arithmetic of locating τ*, on plain (τ, φ, reached) data: where the grid
// and the k-section rounds put their τ's, how a round narrows the bracket, and
// how the first minimum of φ is closed in on when the target is never reached.
// Nothing here solves a terminal problem, so all of it is unit-tested alone
// (tests/sweeps/bracket_test.cpp).
#pragma once

#include <vector>

namespace attain::bracket {

// What the search needs of one solved τ.
struct TauPoint {
  double tau = 0.0;
  double phi = 0.0;
  bool reached = false;  // φ ≤ tolerance
  bool failed = false;   // no finite φ
};

// How much closer than uniform the k-section points cluster around a secant
// estimate of τ*.
inline constexpr double kGuidedShrink = 4.0;

// The grid round's τ's: `points` evenly spaced from tau_min to tau_max, the last
// exactly tau_max.
std::vector<double> grid_taus(double tau_min, double tau_max, int points);

// The first grid index whose point reached, or -1.
int first_reached(const std::vector<TauPoint>& points, const std::vector<int>& grid);

// τ's for one k-section round inside (τ_a, τ_b), φ(a) > tol ≥ φ(b). With a
// secant estimate of where φ crosses the tolerance (through a and the unreached
// point `prev` before it; prev may be null) and `guided`, the refine_points τ's
// cluster around the estimate, kGuidedShrink times closer than uniform spacing;
// otherwise they are uniform.
std::vector<double> ksection_points(const TauPoint& a, const TauPoint* prev, const TauPoint& b, bool guided,
                                    int refine_points, double phi_tolerance);

// A bracket as indices into the points: φ(a) > tol ≥ φ(b); prev is an unreached
// point below a for the secant, or -1.
struct Bracket {
  int a = -1;
  int b = -1;
  int prev = -1;
};

// After a k-section round (its point indices in ascending τ, all inside the
// bracket): b becomes the first that reached, a the last before it. Returns
// whether the round narrowed the bracket as a round should (to at most
// 1/(refine_points + 1) of its width); if not, the next round goes uniform.
bool narrow(const std::vector<TauPoint>& points, const std::vector<int>& round, Bracket& bracket, int refine_points);

// Whether x is a better approach to the target than the incumbent: lower φ, ties
// to the lower τ; failed points never are.
bool nearer(const TauPoint& x, const TauPoint& incumbent);

// The window [lo, hi] in which the first minimum of φ is refined (when the target
// is not reached), and its rounds: the first round solves refine_points + 2
// evenly spaced τ's including both ends, later rounds the refine_points inner ones.
struct MinimumWindow {
  double lo = 0.0;
  double hi = 0.0;
};
std::vector<double> minimum_round_taus(const MinimumWindow& w, int refine_points, bool first_round);
// The next window: one round's spacing either side of the best τ so far, kept in [tau_min, tau_max].
MinimumWindow shrink_window(const MinimumWindow& w, double best_tau, int refine_points, double tau_min, double tau_max);

}  // namespace attain::bracket
