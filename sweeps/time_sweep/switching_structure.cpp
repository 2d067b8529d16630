#include "sweeps/time_sweep/switching_structure.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"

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
      if (!runs.empty() && runs.back().side == s)
        runs.back().end = j + 1;
      else
        runs.push_back({s, j, j + 1});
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
      if (!arcs.empty() && arcs.back().side == run.side)
        arcs.back().end = run.end;
      else
        arcs.push_back(run);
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

}  // namespace attain
