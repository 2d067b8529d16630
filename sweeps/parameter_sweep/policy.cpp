#include "sweeps/parameter_sweep/policy.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"

namespace attain {

std::vector<double> bang_bang_control(const std::vector<ControlArcs>& controls, const std::vector<double>& lower,
                                      const std::vector<double>& upper, double tau, int intervals) {
  const auto m = controls.size();
  std::vector<double> u(static_cast<std::size_t>(intervals) * m, 0.0);
  const double dt = tau / intervals;
  for (std::size_t c = 0; c < m; ++c) {
    const ControlArcs& a = controls[c];
    ATTAIN_ASSERT(a.arcs.find('0') == std::string::npos, "bang-bang arcs only");
    ATTAIN_ASSERT(a.switches.size() + 1 == a.arcs.size(), "one switch between consecutive arcs");
    for (int j = 0; j < intervals; ++j) {
      const double t0 = j * dt, t1 = (j + 1) * dt;
      double sum = 0.0;
      for (std::size_t k = 0; k < a.arcs.size(); ++k) {
        const double begin = k == 0 ? 0.0 : a.switches[k - 1];
        const double end = k + 1 == a.arcs.size() ? tau : a.switches[k];
        const double overlap = std::min(end, t1) - std::max(begin, t0);
        if (overlap > 0.0) sum += overlap * (a.arcs[k] == '+' ? upper[c] : lower[c]);
      }
      // The mean of bound values lies between the bounds; clamped, its round-off does
      // not put it 2e-16 outside them (which `simulate --controls` would report).
      u[static_cast<std::size_t>(j) * m + c] = std::clamp(sum / dt, lower[c], upper[c]);
    }
  }
  return u;
}

bool Policy::bang_bang() const {
  return std::all_of(controls.begin(), controls.end(),
                     [](const ControlArcs& a) { return a.arcs.find('0') == std::string::npos; });
}

Policy make_policy(const TimeSweepConfig& config, const SweepOutcome& outcome) {
  Policy p;
  const int k = outcome.optimal_task;
  if (k < 0 || outcome.tasks[k].status.failed()) return p;
  const TauResult& r = outcome.tasks[k];
  TerminalProblemData d = config.problem;
  d.grid.tau = r.tau;
  d.grid.intervals = r.intervals;
  const TerminalProblem problem(d);
  p.available = true;
  p.reached = outcome.reached;
  p.tau = r.tau;
  p.phi = r.phi;
  p.intervals = r.intervals;
  p.u = r.u;
  p.final_state = r.final_state;
  p.controls = switching_structure(r.u, r.intervals, problem.data().lower, problem.data().upper, r.tau);
  // The sign check needs the terminal problem's costate, which vanishes at τ*:
  // it is taken at the bracket's unreached end when there is one (as `attain sweep` does).
  const int below = outcome.bracket_lo_task;
  const bool use_below = below >= 0 && !outcome.tasks[below].status.failed() && !outcome.tasks[below].u.empty();
  const TauResult& check = use_below ? outcome.tasks[below] : r;
  d.grid.tau = check.tau;
  d.grid.intervals = check.intervals;
  p.sign_agreement = compute_optimal_trajectory(TerminalProblem(d), check.u).sign_agreement;
  return p;
}

}  // namespace attain
