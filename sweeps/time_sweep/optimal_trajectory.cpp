#include "sweeps/time_sweep/optimal_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace attain {

OptimalTrajectory compute_optimal_trajectory(const TerminalProblem& problem, const std::vector<double>& u) {
  OptimalTrajectory o;
  const TimeGrid& grid = problem.grid();
  const int n = problem.num_states(), m = problem.num_controls(), N = grid.intervals;
  const int steps = grid.steps();
  o.tau = grid.tau;
  o.intervals = N;
  o.u = u;
  Rk4Workspace ws;
  std::vector<double> g(u.size());
  problem.cost_gradient(u.data(), g.data(), ws);
  o.x.assign(ws.nodes.begin(), ws.nodes.begin() + static_cast<std::ptrdiff_t>(steps + 1) * n);
  o.psi.assign(ws.costate.begin(), ws.costate.begin() + static_cast<std::ptrdiff_t>(steps + 1) * n);
  for (int k = 0; k <= steps; ++k) o.t.push_back(k * grid.step());
  const double dt = grid.interval_length();
  for (int j = 0; j < N; ++j) o.t_interval_start.push_back(j * dt);
  o.switching_function.resize(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) o.switching_function[k] = g[k] / dt;

  const auto& lo = problem.lower_bounds();
  const auto& hi = problem.upper_bounds();
  o.switching_times.resize(m);
  for (int c = 0; c < m; ++c) {
    const double L = lo[c], H = hi[c], range = H - L;
    // +1 on the upper bound, −1 on the lower, 0 in between (1% of the range).
    auto side = [&](int j) {
      const double v = u[static_cast<std::size_t>(j) * m + c];
      if (range <= 0.0) return 0;
      if (v >= H - 0.01 * range) return 1;
      if (v <= L + 0.01 * range) return -1;
      return 0;
    };
    int bang = 0, agree = 0, judged = 0;
    double sigma_max = 0.0;
    for (int j = 0; j < N; ++j)
      sigma_max = std::max(sigma_max, std::abs(o.switching_function[static_cast<std::size_t>(j) * m + c]));
    int last_side = 0, last_end = 0;  // the last bang interval's side and end index
    for (int j = 0; j < N; ++j) {
      const int sd = side(j);
      if (sd == 0) continue;
      ++bang;
      const double sigma = o.switching_function[static_cast<std::size_t>(j) * m + c];
      if (std::abs(sigma) > 1e-3 * sigma_max) {
        ++judged;
        if ((sd == 1 && sigma < 0.0) || (sd == -1 && sigma > 0.0)) ++agree;
      }
      if (last_side != 0 && sd != last_side) {
        // Intervals between two bangs hold a switch inside them: time spent at the
        // previous bound, equivalently, is the interior values' share of the range.
        double t_switch = last_end * dt;
        for (int i = last_end; i < j; ++i) {
          const double v = u[static_cast<std::size_t>(i) * m + c];
          const double share = last_side == 1 ? (v - L) / range : (H - v) / range;
          t_switch += std::clamp(share, 0.0, 1.0) * dt;
        }
        o.switching_times[c].push_back(t_switch);
      }
      last_side = sd;
      last_end = j + 1;
    }
    o.bang_fraction.push_back(N > 0 ? static_cast<double>(bang) / N : 0.0);
    o.sign_agreement.push_back(judged > 0 ? static_cast<double>(agree) / judged : std::nan(""));
  }
  return o;
}

}  // namespace attain
