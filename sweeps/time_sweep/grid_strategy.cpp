// The concurrent strategy: the whole grid as one round (at the coarse N), the
// bracket around the first τ that reaches verified at full N, then rounds of
// k-section to refine_to; or, when nothing reaches, the first minimum of φ
// closed in on by rounds around the best τ.
#include <algorithm>

#include "engine/validate.hpp"
#include "sweeps/time_sweep/sweep_plan.hpp"

namespace attain::time_sweep {

namespace {

using bracket::Bracket;

class GridStrategy final : public SearchStrategy {
 public:
  void run(SweepPlan& plan) const override {
    const TimeSweepConfig& c = plan.config();
    std::vector<TauTask> grid;
    for (double tau : bracket::grid_taus(c.tau_min, c.tau_max, c.points))
      grid.push_back(plan.task(tau, plan.coarse_intervals(), c.grid_starts));
    const std::vector<int> g = plan.run_round(grid);
    const int first = bracket::first_reached(plan.points(), g);
    if (first >= 0)
      refine_reached(plan, g, first);
    else
      refine_minimum(plan, g);
  }

 private:
  // Bracket [g[lo], g[hi]] on the grid, then verify both ends at full N (moving
  // the bracket if the coarse grid misled), then k-section to refine_to. The first
  // k-section round runs beside the verification, placed by the coarse grid's φ and
  // warm-started from its controls: one synchronisation fewer, and a round with
  // more tasks than threads. Its results count only when the coarse bracket holds.
  static void refine_reached(SweepPlan& plan, const std::vector<int>& g, int first) {
    const TimeSweepConfig& c = plan.config();
    const int full_n = plan.full_intervals();
    int lo = first - 1, hi = first;
    const int below = lo >= 1 ? g[lo - 1] : -1;  // an unreached τ below the bracket, for the secant
    auto full = [&](int grid_index, std::vector<WarmStart> extra) {
      std::vector<WarmStart> w{plan.warm_from(g[grid_index])};
      for (auto& e : extra) w.push_back(std::move(e));
      std::vector<std::string> starts{"warm"};
      starts.insert(starts.end(), c.refine_starts.begin(), c.refine_starts.end());
      starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
      return plan.task(plan.result(g[grid_index]).tau, full_n, starts, std::move(w));
    };
    auto reached = [&](int i) { return plan.result(i).reached; };
    int a = -1, b = -1;      // result indices of the verified bracket ends (a = -1: none below)
    std::vector<int> early;  // the first k-section round, when it ran beside the verification
    if (plan.coarse_intervals() == full_n) {
      a = lo >= 0 ? g[lo] : -1;
      b = g[hi];
    } else {
      std::vector<TauTask> verify{full(hi, {})};
      if (lo >= 0) {
        verify.push_back(full(lo, {}));
        if (plan.result(g[hi]).tau - plan.result(g[lo]).tau > c.refine_to)
          for (TauTask& t : ksection_round(plan, {g[lo], g[hi], below}, true)) verify.push_back(std::move(t));
      }
      const std::vector<int> v = plan.run_round(verify);
      b = v[0];
      a = lo >= 0 ? v[1] : -1;
      early.assign(v.begin() + std::min<std::ptrdiff_t>(2, v.size()), v.end());
      // The early points count whenever the lower end stays unreached at full N and
      // something in (τ_a, τ_b] reaches: the upper end, or else an early point
      // (narrow() then makes the first that reached the new upper end).
      const bool inside_reaches = reached(b) || std::any_of(early.begin(), early.end(), reached);
      if (a < 0 || reached(a) || !inside_reaches) early.clear();
      // Move right while the upper end does not reach at full N (and no early point did) …
      while (early.empty() && !reached(b) && hi + 1 < c.points) {
        a = b;
        ++hi;
        b = plan.run_one(full(hi, {plan.warm_from(a)}));
      }
      // … and left while the lower end does.
      while (a >= 0 && reached(a)) {
        b = a;
        --lo;
        a = lo >= 0 ? plan.run_one(full(lo, {plan.warm_from(b)})) : -1;
      }
      if (early.empty() && !reached(b)) {
        plan.finish_not_reached(
            "the target is reached on the coarse grid (N = " + std::to_string(plan.coarse_intervals()) +
            ") but not at full resolution (N = " + std::to_string(full_n) + ") on [tau_min, tau_max]");
        return;
      }
    }
    if (a < 0) {
      plan.finish_reached_at_start(b, "the target is already reached at tau_min = " + format_number(c.tau_min) +
                                          ": tau* ≤ tau_min; lower tau_min to locate it");
      return;
    }
    Bracket br{a, b, lo >= 1 ? g[lo - 1] : -1};
    bool guided = true;
    if (!early.empty()) guided = bracket::narrow(plan.points(), early, br, c.refine_points);
    while (plan.result(br.b).tau - plan.result(br.a).tau > c.refine_to) {
      const std::vector<int> round = plan.run_round(ksection_round(plan, br, guided));
      // A guided round that missed the crossing leaves a wide bracket: go uniform once.
      guided = bracket::narrow(plan.points(), round, br, c.refine_points);
    }
    plan.finish_reached(br.a, br.b);
  }

  // One k-section round's tasks inside (τ_a, τ_b), warm-started from both ends.
  static std::vector<TauTask> ksection_round(SweepPlan& plan, const Bracket& br, bool guided) {
    const TimeSweepConfig& c = plan.config();
    std::vector<TauTask> round;
    const bracket::TauPoint* prev = br.prev >= 0 ? &plan.point(br.prev) : nullptr;
    for (double tau :
         bracket::ksection_points(plan.point(br.a), prev, plan.point(br.b), guided, c.refine_points, c.phi_tolerance)) {
      std::vector<std::string> starts{"warm"};
      for (const auto& s : c.refine_starts)
        if (s != "warm") starts.push_back(s);
      // Both ends warm-start, the reached one first (a solve that reaches stops
      // there). One start alone is not enough: the problem is not convex, and
      // measured on the cylindrical robot, b's control compressed in time missed
      // points that a's control stretched in time reached (τ* off by 1e-3).
      round.push_back(plan.task(tau, plan.full_intervals(), starts, {plan.warm_from(br.b), plan.warm_from(br.a)}));
    }
    return round;
  }

  // φ never reaches the tolerance on the grid: refine its first minimum at full N.
  static void refine_minimum(SweepPlan& plan, const std::vector<int>& g) {
    const TimeSweepConfig& c = plan.config();
    int best = -1;  // the grid point nearest the target; failed points never are
    for (int i = 0; i < c.points; ++i)
      if (!plan.point(g[i]).failed && (best < 0 || plan.result(g[i]).phi < plan.result(g[best]).phi)) best = i;
    if (best < 0) {
      plan.finish_not_reached("no terminal problem of the grid could be solved on [tau_min, tau_max] = [" +
                              format_number(c.tau_min) + ", " + format_number(c.tau_max) + "]");
      return;
    }
    bracket::MinimumWindow window{plan.result(g[std::max(best - 1, 0)]).tau,
                                  plan.result(g[std::min(best + 1, c.points - 1)]).tau};
    std::vector<WarmStart> warm{plan.warm_from(g[best])};
    std::vector<std::string> starts{"warm"};
    for (const auto& s : c.grid_starts) starts.push_back(s);
    bool first_round = true;
    int best_idx = -1;
    while (first_round || window.hi - window.lo > c.refine_to) {
      std::vector<TauTask> round;
      for (double tau : bracket::minimum_round_taus(window, c.refine_points, first_round))
        round.push_back(plan.task(tau, plan.full_intervals(), starts, warm));
      for (int idx : plan.run_round(round))
        if (!plan.point(idx).failed && (best_idx < 0 || bracket::nearer(plan.point(idx), plan.point(best_idx))))
          best_idx = idx;
      if (best_idx < 0) break;
      window = bracket::shrink_window(window, plan.result(best_idx).tau, c.refine_points, c.tau_min, c.tau_max);
      warm = {plan.warm_from(best_idx)};
      starts = {"warm"};
      first_round = false;
    }
    plan.finish_not_reached("the target is not reached on [tau_min, tau_max] = [" + format_number(c.tau_min) + ", " +
                            format_number(c.tau_max) + "]");
  }
};

}  // namespace

std::unique_ptr<SearchStrategy> make_grid_strategy() { return std::make_unique<GridStrategy>(); }

}  // namespace attain::time_sweep
