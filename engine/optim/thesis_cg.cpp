// The thesis's conjugate-gradient method with its Lagrange cubic step (chapter II
// §2.5 Steps 4–6, Appendix A and subroutines COGRAD/MINAP/POLYN of Appendix B).
//
// Where the Fortran listing and the text differ, the text is followed:
//  * the direction is s_n = −g_n + β s_{n−1}, β = ‖g_n‖²/‖g_{n−1}‖² (the listing's
//    SEARCH computes VALUO/VALUO, a typo for the new/old ratio);
//  * iterates are clipped to the bounds (Step 6.i–ii). The gradient is projected:
//    components pushing a variable further out of an active bound are zeroed, so
//    that the Step 6.2 test ‖g‖ = 0 can be met at a constrained minimum;
//  * the step: trial steps are doubled or halved from the previous step until they
//    bracket a minimum of J along s (MINAP), a cubic is interpolated through the
//    last four trials (POLYN, eq. A.1) and its minimiser (eq. A.2) is tried; the
//    best point found is taken. A trial is accepted only when it lowers J, and
//    the halving goes on while no trial has (the listing's MINAP stops at the
//    first rise, which on a curved valley stops above J and ends the search).
// Added for robustness, not in the thesis: a restart along −g when s is not a
// descent direction or every n iterations.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <tuple>

#include "engine/optim/optimizer.hpp"

namespace attain {

namespace {

struct Trial {
  double alpha;
  double cost;
};

// Minimiser of the cubic through four points (Lagrange form expanded into
// a α³ + b α² + c α + d, eq. A.1–A.2); NaN when the cubic has no interior minimum.
double cubic_minimiser(const std::array<Trial, 4>& p) {
  double a = 0.0, b = 0.0, c = 0.0;
  for (int i = 0; i < 4; ++i) {
    double denom = 1.0, s1 = 0.0, s2 = 0.0;
    std::array<double, 3> o{};
    int k = 0;
    for (int j = 0; j < 4; ++j)
      if (j != i) {
        denom *= p[i].alpha - p[j].alpha;
        o[k++] = p[j].alpha;
      }
    if (denom == 0.0) return std::nan("");
    s1 = o[0] + o[1] + o[2];
    s2 = o[0] * o[1] + o[0] * o[2] + o[1] * o[2];
    const double w = p[i].cost / denom;
    a += w;
    b -= w * s1;
    c += w * s2;
  }
  // J'(α) = 3a α² + 2b α + c = 0; the minimiser has J'' = 6aα + 2b > 0.
  if (std::abs(a) < 1e-300) return b > 0.0 ? -c / (2.0 * b) : std::nan("");
  const double disc = b * b - 3.0 * a * c;
  if (disc < 0.0) return std::nan("");
  return (-b + std::sqrt(disc)) / (3.0 * a);
}

}  // namespace

OptimizerSummary minimize_thesis_cg(BoxObjective& objective, const std::vector<double>& lower,
                                    const std::vector<double>& upper, std::vector<double>& x,
                                    const OptimizerOptions& options) {
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], lower[i], upper[i]);
  std::vector<double> g(n), s(n, 0.0), trial(n), best_trial(n);
  OptimizerSummary summary;

  auto project_gradient = [&](std::vector<double>& grad) {
    double norm2 = 0.0, inf = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if ((x[i] <= lower[i] && grad[i] > 0.0) || (x[i] >= upper[i] && grad[i] < 0.0)) grad[i] = 0.0;
      norm2 += grad[i] * grad[i];
      inf = std::max(inf, std::abs(grad[i]));
    }
    return std::pair{norm2, inf};
  };
  // J at clip(x + α s).
  auto cost_along = [&](double alpha) {
    for (std::size_t i = 0; i < n; ++i) trial[i] = std::clamp(x[i] + alpha * s[i], lower[i], upper[i]);
    ++summary.cost_evaluations;
    const double c = objective.cost(trial.data());
    return std::isfinite(c) ? c : std::numeric_limits<double>::infinity();
  };

  double J = objective.cost_gradient(x.data(), g.data());
  ++summary.gradient_evaluations;
  if (!std::isfinite(J)) {
    summary.reason = StopReason::kNumericalFailure;
    summary.message = "the cost is not finite at the starting point";
    summary.cost = J;
    return summary;
  }
  auto [gnorm2, ginf] = project_gradient(g);
  IterationTracer tracer(options, n);
  tracer.record(summary, J, ginf, x.data());
  double gnorm2_previous = 0.0;
  double alpha = 0.0;  // the previous step, the next line search's first trial
  int since_restart = 0;
  bool just_restarted = false;

  for (;;) {
    if (J > options.cost_floor && ginf <= options.projected_gradient_tolerance) {
      summary.reason = StopReason::kProjectedGradient;
      break;
    }
    if (stop_at_floor_or_limit(J, options, summary)) break;
    // Step 5: the conjugate direction, restarted when it is not a descent direction.
    const bool restart = summary.iterations == 0 || since_restart >= static_cast<int>(n);
    const double beta = restart ? 0.0 : gnorm2 / gnorm2_previous;
    if (restart) since_restart = 0;
    double slope = 0.0, sinf = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      s[i] = -g[i] + beta * s[i];
      slope += s[i] * g[i];
    }
    if (!restart && slope >= 0.0) {
      for (std::size_t i = 0; i < n; ++i) s[i] = -g[i];
      slope = -gnorm2;
      since_restart = 0;
    }
    for (std::size_t i = 0; i < n; ++i) sinf = std::max(sinf, std::abs(s[i]));
    if (sinf == 0.0) {
      summary.reason = StopReason::kProjectedGradient;
      break;
    }
    // Step 6 / Appendix A: bracket along s by halving or doubling, then a cubic.
    if (alpha <= 0.0) alpha = 1e-2 / sinf;  // first step: 1% of the largest component
    Trial best{0.0, J};
    auto eval = [&](double a) {
      const Trial t{a, cost_along(a)};
      if (t.cost < best.cost) {
        best = t;
        best_trial = trial;
      }
      return t;
    };
    // J's resolution (Step 6.iii's δ): a step whose first-order decrease is below it
    // cannot be told from no step.
    const double resolution = options.cost_change_tolerance * std::max(std::abs(J), 1.0);
    const double first_step = alpha;
    std::vector<Trial> pts{eval(alpha), eval(2.0 * alpha)};  // ascending in α
    const double first_cost = pts[0].cost;
    if (pts[0].cost <= pts[1].cost || !(pts[1].cost < J)) {
      // The minimum lies below 2α (or 2α does not lower J): halve until a trial
      // lowers J and the one below it is higher. A rise between two trials that
      // are both above J is no bracket: s is a descent direction, so J falls
      // somewhere nearer 0, and the search goes on (MINAP stopped there).
      for (int k = 0; k < 60; ++k) {
        pts.insert(pts.begin(), eval(0.5 * pts.front().alpha));
        if (pts[0].cost > pts[1].cost && pts[1].cost < J) break;
        if (!(best.cost < J) && -slope * pts.front().alpha <= resolution) break;  // below J's resolution
      }
      if (pts.size() < 4) pts.insert(pts.begin(), Trial{0.0, J});
      pts.resize(4);
    } else {
      // Still descending at 2α: double until J rises.
      for (int k = 0; k < 50; ++k) {
        pts.push_back(eval(2.0 * pts.back().alpha));
        if (pts.back().cost > pts[pts.size() - 2].cost) break;
      }
      if (pts.size() < 4) pts.insert(pts.begin(), Trial{0.0, J});
      pts.erase(pts.begin(), pts.end() - 4);
    }
    const double a_star = cubic_minimiser({pts[0], pts[1], pts[2], pts[3]});
    if (std::isfinite(a_star) && a_star > pts[0].alpha && a_star < pts[3].alpha) eval(a_star);
    if (!(best.cost < J)) {
      if (just_restarted || restart) {
        // No step along −g lowered J. The parabola through J, the slope and the first
        // trial (a step of the problem's own scale: the previous one, or 1 % of the
        // largest component) has its curvature c > 0 (the trial did not lower J), and
        // promises at most slope²/(2c). Within J's resolution, J cannot change by more
        // than Step 6.iii's δ along −g: that step's convergence, at round-off. Above it,
        // a gradient that no step follows is a failure (a wrong gradient, a noisy cost).
        const double curvature = 2.0 * (first_cost - J - slope * first_step) / (first_step * first_step);
        if (std::isfinite(first_cost) && curvature > 0.0 && slope * slope / (2.0 * curvature) <= resolution) {
          summary.reason = StopReason::kCostChange;
          break;
        }
        summary.reason = StopReason::kLineSearchFailure;
        summary.message = "no trial step along the steepest-descent direction lowered J";
        break;
      }
      // Conjugacy lost: try once more along −g with a fresh step.
      since_restart = static_cast<int>(n);
      alpha = 0.0;
      just_restarted = true;
      continue;
    }
    just_restarted = false;
    x = best_trial;
    alpha = best.alpha;
    const double J_previous = J;
    J = objective.cost_gradient(x.data(), g.data());
    ++summary.gradient_evaluations;
    ++summary.iterations;
    ++since_restart;
    gnorm2_previous = gnorm2;
    std::tie(gnorm2, ginf) = project_gradient(g);
    tracer.record(summary, J, ginf, x.data());
    if (std::abs(J_previous - J) <= options.cost_change_tolerance * std::max(std::abs(J), 1.0) &&
        J > options.cost_floor) {
      summary.reason = StopReason::kCostChange;
      break;
    }
  }
  summary.cost = J;
  tracer.finish(summary);
  return summary;
}

}  // namespace attain
