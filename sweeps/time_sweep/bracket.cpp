#include "sweeps/time_sweep/bracket.hpp"

#include <algorithm>

namespace attain::bracket {

std::vector<double> grid_taus(double tau_min, double tau_max, int points) {
  std::vector<double> taus;
  for (int i = 0; i < points; ++i)
    taus.push_back(i + 1 == points ? tau_max : tau_min + i * (tau_max - tau_min) / (points - 1));
  return taus;
}

int first_reached(const std::vector<TauPoint>& points, const std::vector<int>& grid) {
  for (int i = 0; i < static_cast<int>(grid.size()); ++i)
    if (points[grid[i]].reached) return i;
  return -1;
}

std::vector<double> ksection_points(const TauPoint& a, const TauPoint* prev, const TauPoint& b, bool guided,
                                    int refine_points, double phi_tolerance) {
  const int p = refine_points;
  const double ta = a.tau, tb = b.tau, w = tb - ta;
  std::vector<double> taus;
  if (guided && prev != nullptr) {
    const double fa = a.phi, fp = prev->phi, tp = prev->tau;
    if (tp < ta && fp > fa && fa > phi_tolerance) {
      const double slope = (fp - fa) / (ta - tp);
      const double h = w / (p + 1) / kGuidedShrink;
      const double half = 0.5 * (p + 1) * h;
      const double guess = std::clamp(ta + (fa - phi_tolerance) / slope, ta + half, tb - half);
      for (int j = 1; j <= p; ++j) taus.push_back(guess + (j - 0.5 * (p + 1)) * h);
      return taus;
    }
  }
  for (int j = 1; j <= p; ++j) taus.push_back(ta + j * w / (p + 1));
  return taus;
}

bool narrow(const std::vector<TauPoint>& points, const std::vector<int>& round, Bracket& bracket, int refine_points) {
  const double width = points[bracket.b].tau - points[bracket.a].tau;
  Bracket next = bracket;
  for (int idx : round) {
    if (points[idx].reached) {
      next.b = idx;
      break;
    }
    next.prev = next.a;
    next.a = idx;
  }
  bracket = next;
  return points[bracket.b].tau - points[bracket.a].tau <= width / (refine_points + 1);
}

bool nearer(const TauPoint& x, const TauPoint& incumbent) {
  if (x.failed) return false;
  return x.phi < incumbent.phi || (x.phi == incumbent.phi && x.tau < incumbent.tau);
}

std::vector<double> minimum_round_taus(const MinimumWindow& w, int refine_points, bool first_round) {
  const int p = refine_points;
  std::vector<double> taus;
  for (int j = first_round ? 0 : 1; j <= (first_round ? p + 1 : p); ++j)
    taus.push_back(w.lo + j * (w.hi - w.lo) / (p + 1));
  return taus;
}

MinimumWindow shrink_window(const MinimumWindow& w, double best_tau, int refine_points, double tau_min,
                            double tau_max) {
  const double step = (w.hi - w.lo) / (refine_points + 1);
  return {std::max(tau_min, best_tau - step), std::min(tau_max, best_tau + step)};
}

}  // namespace attain::bracket
