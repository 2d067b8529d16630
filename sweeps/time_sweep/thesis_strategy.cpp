#include <algorithm>

#include "engine/validate.hpp"
#include "sweeps/time_sweep/sweep_plan.hpp"

namespace attain::time_sweep {

namespace {

// The thesis's sequential search (Step 7): τ stepped forward by Δτ, warm-started
// from the previous τ, while φ decreases; then bisection of the bracket, or Δτ
// halved around the best τ when the target is not reached.
class ThesisStrategy final : public SearchStrategy {
 public:
  void run(SweepPlan& plan) const override {
    const TimeSweepConfig& c = plan.config();
    const int full_n = plan.full_intervals();
    const double delta = (c.tau_max - c.tau_min) / (c.points - 1);
    int cur = plan.run_one(plan.task(c.tau_min, full_n, c.grid_starts));
    if (plan.result(cur).reached) {
      plan.finish_reached_at_start(cur, "the target is already reached at tau_min = " + format_number(c.tau_min));
      return;
    }
    for (int k = 1; k < c.points; ++k) {
      const double tau = std::min(c.tau_max, c.tau_min + k * delta);
      const int next = plan.run_one(plan.task(tau, full_n, {"warm"}, {plan.warm_from(cur)}));
      if (plan.result(next).reached) {
        bisect(plan, cur, next);
        return;
      }
      // Past a local minimum of φ, or a τ that could not be solved (NaN compares false).
      if (plan.point(next).failed || plan.result(next).phi > plan.result(cur).phi) break;
      cur = next;
    }
    // Not reached: halve Δτ around the best τ (Step 7.i–iii).
    double step = delta;
    while (step > c.refine_to) {
      step *= 0.5;
      int best = cur;
      for (double tau : {plan.result(cur).tau - step, plan.result(cur).tau + step}) {
        if (tau < c.tau_min || tau > c.tau_max) continue;
        const int r = plan.run_one(plan.task(tau, full_n, {"warm"}, {plan.warm_from(cur)}));
        if (plan.result(r).phi < plan.result(best).phi) best = r;
      }
      cur = best;
    }
    plan.finish_not_reached("the target is not reached on [tau_min, tau_max] = [" + format_number(c.tau_min) + ", " +
                            format_number(c.tau_max) + "]");
  }

 private:
  // Sequential bisection of [a, b] (φ(a) > tol ≥ φ(b)), one τ at a time.
  static void bisect(SweepPlan& plan, int a, int b) {
    while (plan.result(b).tau - plan.result(a).tau > plan.config().refine_to) {
      const double mid = 0.5 * (plan.result(a).tau + plan.result(b).tau);
      const int r =
          plan.run_one(plan.task(mid, plan.full_intervals(), {"warm"}, {plan.warm_from(b), plan.warm_from(a)}));
      if (plan.result(r).reached)
        b = r;
      else
        a = r;
    }
    plan.finish_reached(a, b);
  }
};

}  // namespace

std::unique_ptr<SearchStrategy> make_thesis_strategy() { return std::make_unique<ThesisStrategy>(); }

}  // namespace attain::time_sweep
