#include "sweeps/parameter_sweep/policy.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/problems/switching_time_newton.hpp"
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

namespace {

// What a polish result says for the policy table's `polish` column.
std::string polish_words(const PolishResult& polish) {
  if (polish.status.empty()) return "not polished (--no-polish)";
  if (polish.polished && polish.certificate.certified) return "polished and certified";
  if (polish.polished) return "polished, not certified: " + polish.certificate.verdict;
  return polish.status;
}

}  // namespace

// Per control, the switching-time problem's own sequences (switching_time::split/merge),
// the arcs named by the bound each sits on.
std::vector<ControlArcs> arcs_of(const BangBangControl& control, const std::vector<double>& lower,
                                 const std::vector<double>& upper) {
  const std::vector<switching_time::Sequence> seq = switching_time::split(control);
  std::vector<ControlArcs> out(seq.size());
  for (std::size_t j = 0; j < seq.size(); ++j) {
    for (double v : seq[j].values) out[j].arcs += std::abs(v - upper[j]) <= std::abs(v - lower[j]) ? '+' : '-';
    out[j].switches = seq[j].times;
    out[j].bang_fraction = 1.0;
  }
  return out;
}

BangBangControl bang_bang_of(const std::vector<ControlArcs>& controls, const std::vector<double>& lower,
                             const std::vector<double>& upper, double tau) {
  std::vector<switching_time::Sequence> seq(controls.size());
  for (std::size_t j = 0; j < controls.size(); ++j) {
    for (char arc : controls[j].arcs) seq[j].values.push_back(arc == '+' ? upper[j] : lower[j]);
    seq[j].times = controls[j].switches;
  }
  return switching_time::merge(seq, tau, nullptr);
}

Policy make_policy(const TimeSweepConfig& config, const SweepOutcome& outcome, const PolishResult& polish) {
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
  p.polish = polish_words(polish);
  if (polish.polished && polish.certificate.certified && outcome.reached &&
      polish.control.num_controls == static_cast<int>(p.controls.size())) {
    // The certified τ* and switching times; the stored control is what they give on N
    // intervals, and its φ and x(τ) are that control's under the grid's RK4.
    const std::vector<double>& lower = problem.data().lower;
    const std::vector<double>& upper = problem.data().upper;
    p.polished = true;
    p.tau = polish.tau;
    p.controls = arcs_of(polish.control, lower, upper);
    p.u = bang_bang_control(p.controls, lower, upper, p.tau, p.intervals);
    const TerminalProblem at_tau = problem.with_tau(p.tau);
    Rk4Workspace ws;
    p.phi = std::sqrt(2.0 * at_tau.cost(p.u.data(), ws));
    const int n = at_tau.num_states();
    const auto end = ws.nodes.begin() + static_cast<std::ptrdiff_t>(at_tau.grid().steps() + 1) * n;
    p.final_state.assign(end - n, end);
  }
  return p;
}

}  // namespace attain
