#include "sweeps/parameter_sweep/policy.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"

namespace attain {

namespace {

struct Run {
  int side = 0;  // +1, −1, 0
  int begin = 0, end = 0;
};

}  // namespace

std::vector<ControlArcs> switching_structure(const std::vector<double>& u, int intervals,
                                             const std::vector<double>& lower, const std::vector<double>& upper,
                                             double tau) {
  const auto m = lower.size();
  ATTAIN_ASSERT(u.size() == static_cast<std::size_t>(intervals) * m, "a control of N x m values");
  const double dt = tau / intervals;
  std::vector<ControlArcs> out(m);
  for (std::size_t c = 0; c < m; ++c) {
    const double L = lower[c], H = upper[c], range = H - L;
    auto value = [&](int j) { return u[static_cast<std::size_t>(j) * m + c]; };
    auto side = [&](int j) {
      if (range <= 0.0) return 1;  // a control held fixed sits on its (one) bound
      if (value(j) >= H - 0.01 * range) return 1;
      if (value(j) <= L + 0.01 * range) return -1;
      return 0;
    };
    std::vector<Run> runs;
    int on_bound = 0;
    for (int j = 0; j < intervals; ++j) {
      const int s = side(j);
      on_bound += s != 0 ? 1 : 0;
      if (!runs.empty() && runs.back().side == s) runs.back().end = j + 1;
      else runs.push_back({s, j, j + 1});
    }
    // Short runs off the bounds are switches (between different bounds), blips
    // (between the same bound: merged into it) or, at either end of [0, τ], part of
    // the arc beside them; the rest are interior arcs (see ControlArcs).
    std::vector<Run> arcs;
    const int longest_switch = std::max(kMaxSwitchIntervals, intervals / 20);
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const Run& run = runs[r];
      const int length = run.end - run.begin;
      const bool between_different = r > 0 && r + 1 < runs.size() && runs[r - 1].side != runs[r + 1].side;
      const bool absorbed = length <= (between_different ? longest_switch : kMaxSwitchIntervals);
      if (run.side == 0 && absorbed && runs.size() > 1) continue;
      if (!arcs.empty() && arcs.back().side == run.side) arcs.back().end = run.end;
      else arcs.push_back(run);
    }
    ControlArcs& a = out[c];
    a.bang_fraction = intervals > 0 ? static_cast<double>(on_bound) / intervals : 0.0;
    for (std::size_t k = 0; k < arcs.size(); ++k) {
      a.arcs += arcs[k].side > 0 ? '+' : arcs[k].side < 0 ? '-' : '0';
      if (k == 0) continue;
      const Run& prev = arcs[k - 1];
      const Run& next = arcs[k];
      double t = prev.end * dt;
      if (prev.side != 0 && next.side != 0) {
        // The intervals between two bang arcs hold the switch: the time spent at
        // the earlier bound is the interior values' share of the range.
        for (int i = prev.end; i < next.begin; ++i) {
          const double share = prev.side == 1 ? (value(i) - L) / range : (H - value(i)) / range;
          t += std::clamp(share, 0.0, 1.0) * dt;
        }
      }
      a.switches.push_back(t);
    }
  }
  return out;
}

std::string structure_text(const std::vector<ControlArcs>& controls) {
  std::string s;
  for (std::size_t c = 0; c < controls.size(); ++c) s += (c ? " / " : "") + controls[c].arcs;
  return s;
}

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
      u[static_cast<std::size_t>(j) * m + c] = sum / dt;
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
