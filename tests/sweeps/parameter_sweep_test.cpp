// The parameter sweep: the double integrator over a grid of x0 against its
// closed-form minimum times; every grid point equal, task for task, to the single
// sweep of its values; independence of threads and of how many points run at
// once; stop and resume; the switching structure and the grid's checks.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"
#include "models/registry.hpp"
#include "sweeps/parameter_sweep.hpp"
#include "sweeps/parameter_sweep/policy_table.hpp"
#include "sweeps/time_sweep/optimal_trajectory.hpp"
#include "support/trace_checks.hpp"

namespace attain {
namespace {

// x1' = x2, x2' = u, |u| ≤ 1, from (a, b) to rest at the origin: above the
// switching curve a = −b|b|/2, u = −1 then +1, τ* = b + 2√(a + b²/2); below it the
// mirror image.
double double_integrator_minimum_time(double a, double b) {
  const double s = a + 0.5 * b * std::abs(b);
  if (s > 0.0) return b + 2.0 * std::sqrt(a + 0.5 * b * b);
  if (s < 0.0) return -b + 2.0 * std::sqrt(-a + 0.5 * b * b);
  return std::abs(b);
}

TimeSweepConfig double_integrator_base(int intervals) {
  TimeSweepConfig c;
  c.problem.model = ModelRegistry::builtin().create("double_integrator");
  c.problem.x0 = {1.0, 0.0};
  c.problem.target = {0.0, 0.0};
  c.problem.grid = {6.0, intervals, 1};
  c.tau_min = 0.2;
  c.tau_max = 6.0;
  c.points = 16;
  c.phi_tolerance = 1e-5;
  c.refine_to = 1e-4;
  c.threads = 2;
  return c;
}

SweptAxis axis(std::string name, SweptQuantity q, int index, std::vector<double> values) {
  SweptAxis a;
  a.name = std::move(name);
  a.quantity = q;
  a.index = index;
  a.values = std::move(values);
  return a;
}

ParameterSweepConfig x0_grid(int intervals) {
  ParameterSweepConfig c;
  c.base = double_integrator_base(intervals);
  c.grid.axes = {axis("x0.x1", SweptQuantity::kInitialState, 0, {0.5, 1.0, 2.0}),
                 axis("x0.x2", SweptQuantity::kInitialState, 1, {-1.0, 0.0, 0.75})};
  c.concurrent_points = 4;
  return c;
}

void expect_same_sweep(const SweepOutcome& a, const SweepOutcome& b, const std::string& where) {
  ASSERT_EQ(a.tasks.size(), b.tasks.size()) << where;
  EXPECT_EQ(a.reached, b.reached) << where;
  EXPECT_EQ(a.tau_star, b.tau_star) << where;  // bit for bit
  EXPECT_EQ(a.optimal_task, b.optimal_task) << where;
  EXPECT_EQ(a.message, b.message) << where;
  for (std::size_t k = 0; k < a.tasks.size(); ++k) {
    EXPECT_EQ(a.tasks[k].tau, b.tasks[k].tau) << where << " task " << k;
    EXPECT_EQ(a.tasks[k].J, b.tasks[k].J) << where << " task " << k;
    EXPECT_EQ(a.tasks[k].round, b.tasks[k].round) << where << " task " << k;
    testing::expect_same_trace(a.tasks[k].trace, b.tasks[k].trace, where + " task " + std::to_string(k));
  }
}

// With the polish (the default) every point's policy holds the certified τ* (the closed
// form to 1e-9); without it, the grid's τ* and control (φ within the sweep's tolerance).
class DoubleIntegratorGrid : public ::testing::TestWithParam<bool> {};

TEST_P(DoubleIntegratorGrid, MatchesTheClosedFormAtEveryPoint) {
  const int N = 200;
  const bool polish = GetParam();
  ParameterSweepConfig c = x0_grid(N);
  c.polish = polish;
  const ParameterSweepOutcome o = run_parameter_sweep(c);
  ASSERT_EQ(o.points.size(), 9u);
  for (int p = 0; p < 9; ++p) {
    const std::vector<double> v = c.grid.values(p);
    const double exact = double_integrator_minimum_time(v[0], v[1]);
    const PointOutcome& po = o.points[p];
    ASSERT_TRUE(po.sweep.reached) << c.grid.describe(p) << ": " << po.sweep.message;
    // The sweep's tolerance plus the O(τ/N) of piecewise-constant controls.
    EXPECT_NEAR(po.sweep.tau_star, exact, c.base.refine_to + 2.0 * exact / N) << c.grid.describe(p);
    ASSERT_TRUE(po.policy.available);
    const double s = v[0] + 0.5 * v[1] * std::abs(v[1]);
    if (!polish) EXPECT_FALSE(po.policy.polished) << c.grid.describe(p);
    // On the switching curve (x0 = (0.5, −1)) a single arc, τ* alone to polish.
    if (polish && s != 0.0) EXPECT_TRUE(po.policy.polished) << c.grid.describe(p) << ": " << po.policy.polish;
    if (po.policy.polished) {
      EXPECT_NEAR(po.policy.tau, exact, 1e-9) << c.grid.describe(p);
      EXPECT_EQ(po.policy.tau, po.polish.tau);
      EXPECT_EQ(po.policy.polish, "polished and certified");
    } else {
      EXPECT_EQ(po.policy.tau, po.sweep.tau_star);
    }
    ASSERT_EQ(po.policy.controls.size(), 1u);
    // Bang-bang with one switch, starting on the side the switching curve says;
    // on the curve itself (x0 = (0.5, −1)) a single arc.
    EXPECT_EQ(po.policy.controls[0].arcs, s > 0.0 ? "-+" : s < 0.0 ? "+-" : "+") << c.grid.describe(p);
    EXPECT_EQ(po.policy.controls[0].switches.size(), s == 0.0 ? 0u : 1u);
    EXPECT_TRUE(po.policy.bang_bang());
    // The control of the table, simulated again, is the one the sweep kept.
    TimeSweepConfig at = c.grid.config_at(c.base, p);
    at.problem.grid.tau = po.policy.tau;
    at.problem.grid.intervals = po.policy.intervals;
    Rk4Workspace ws;
    const double J = TerminalProblem(at.problem).cost(po.policy.u.data(), ws);
    EXPECT_DOUBLE_EQ(std::sqrt(2.0 * J), po.policy.phi) << c.grid.describe(p);
    // The grid's control is within the tolerance; the polished switching time averaged into
    // its interval of the grid's RK4 misses by the O(Δt²) of that average (2.6e-5 at N = 200:
    // the exact bang-bang control reaches the target, which the certificate shows).
    EXPECT_LE(std::sqrt(2.0 * J), po.policy.polished ? 1e-4 : c.base.phi_tolerance) << c.grid.describe(p);
  }
}

INSTANTIATE_TEST_SUITE_P(ParameterSweep, DoubleIntegratorGrid, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Polished" : "GridOnly"; });

TEST(ParameterSweep, ATargetAxisAndAParameterAxisMatchTheirClosedForms) {
  // From rest at the origin to rest at (a, 0): τ* = 2√a.
  ParameterSweepConfig c;
  c.base = double_integrator_base(100);
  c.base.problem.x0 = {0.0, 0.0};
  c.grid.axes = {axis("target.x1", SweptQuantity::kTarget, 0, {0.25, 1.0, 2.25})};
  ParameterSweepOutcome o = run_parameter_sweep(c);
  for (int p = 0; p < 3; ++p) {
    const double exact = 2.0 * std::sqrt(c.grid.values(p)[0]);
    EXPECT_NEAR(o.points[p].sweep.tau_star, exact, c.base.refine_to + 2.0 * exact / 100) << c.grid.describe(p);
  }
  // The oscillator x'' = −ω²x + u from (a, 0): in the time s = ωt and the state
  // (ω²x, ω dx/dt) it is the unit oscillator from (ω²a, 0), so τ*(ω) = τ*₁(ω²a)/ω.
  ParameterSweepConfig h;
  h.base = double_integrator_base(200);
  h.base.problem.model = ModelRegistry::builtin().create("harmonic_oscillator");
  h.base.problem.x0 = {0.5, 0.0};
  h.grid.axes = {axis("omega", SweptQuantity::kParameter, 0, {1.0, 1.5})};
  o = run_parameter_sweep(h);
  const double a = 0.5;
  auto unit = [](double x) {  // the unit oscillator's minimum time from (x, 0), 0 < x < 2
    const double p1 = (x * x + 2.0 * x) / 4.0, p2 = -std::sqrt(1.0 - (p1 - 1.0) * (p1 - 1.0));
    return std::atan2(-p2, p1 + 1.0) + M_PI - std::acos(p1 - 1.0);
  };
  for (int p = 0; p < 2; ++p) {
    const double w = h.grid.values(p)[0], exact = unit(w * w * a) / w;
    EXPECT_NEAR(o.points[p].sweep.tau_star, exact, h.base.refine_to + 2.0 * exact / 200) << h.grid.describe(p);
  }
}

TEST(ParameterSweep, EveryGridPointIsTheSingleSweepOfItsValues) {
  const ParameterSweepConfig c = x0_grid(100);
  const ParameterSweepOutcome o = run_parameter_sweep(c);
  for (int p = 0; p < static_cast<int>(c.grid.size()); ++p) {
    const SweepOutcome single = run_time_sweep(c.grid.config_at(c.base, p));
    expect_same_sweep(o.points[p].sweep, single, c.grid.describe(p));
    // The policy's τ* and switches are those `attain sweep` polishes for the single sweep.
    const PolishResult polished = polish_keeping_the_sweep(c.grid.config_at(c.base, p), single);
    const Policy& policy = o.points[p].policy;
    if (polished.polished && polished.certificate.certified) {
      ASSERT_TRUE(policy.polished) << c.grid.describe(p) << ": " << policy.polish;
      EXPECT_EQ(policy.tau, polished.tau) << c.grid.describe(p);
      EXPECT_EQ(policy.controls[0].switches, polished.control.times_of(0)) << c.grid.describe(p);
    } else {
      // Otherwise those it prints from the grid solution.
      EXPECT_FALSE(policy.polished) << c.grid.describe(p);
      const TauResult& best = single.tasks[single.optimal_task];
      TimeSweepConfig at = c.grid.config_at(c.base, p);
      at.problem.grid.tau = best.tau;
      at.problem.grid.intervals = best.intervals;
      const OptimalTrajectory t = compute_optimal_trajectory(TerminalProblem(at.problem), best.u);
      EXPECT_EQ(policy.controls[0].switches, t.switching_times[0]) << c.grid.describe(p);
    }
  }
}

TEST(ParameterSweep, ResultsDoNotDependOnThreadsOrOnHowManyPointsRunAtOnce) {
  ParameterSweepConfig a = x0_grid(60);
  a.base.threads = 1;
  a.concurrent_points = 1;
  ParameterSweepConfig b = x0_grid(60);
  b.base.threads = 2;
  b.concurrent_points = 9;
  const ParameterSweepOutcome oa = run_parameter_sweep(a), ob = run_parameter_sweep(b);
  ASSERT_EQ(oa.points.size(), ob.points.size());
  EXPECT_EQ(oa.tasks, ob.tasks);
  EXPECT_GT(oa.rounds, ob.rounds);  // one point at a time: more, narrower rounds
  for (std::size_t p = 0; p < oa.points.size(); ++p)
    expect_same_sweep(oa.points[p].sweep, ob.points[p].sweep, a.grid.describe(static_cast<int>(p)));
}

TEST(ParameterSweep, AStoppedRunResumesToTheSameResults) {
  const ParameterSweepConfig c = x0_grid(60);
  std::vector<PointTauResult> rows;
  const ParameterSweepOutcome whole = run_parameter_sweep(c, [&](const PointTauResult& r) { rows.push_back(r); });
  ASSERT_EQ(static_cast<std::int64_t>(rows.size()), whole.tasks);
  // Stop after a third of the tasks; keep what the sink saw, as the journal does.
  std::vector<PointTauResult> kept;
  std::atomic<int> seen{0};
  EXPECT_THROW(run_parameter_sweep(
                   c, [&](const PointTauResult& r) { kept.push_back(r), ++seen; }, nullptr,
                   [&] { return seen.load() >= whole.tasks / 3; }),
               RunStopped);
  ASSERT_FALSE(kept.empty());
  ASSERT_LT(static_cast<std::int64_t>(kept.size()), whole.tasks);
  int solved_again = 0;
  const ParameterSweepOutcome resumed = run_parameter_sweep(
      c, [&](const PointTauResult&) { ++solved_again; }, &kept);
  EXPECT_EQ(solved_again + static_cast<int>(kept.size()), whole.tasks);
  for (std::size_t p = 0; p < whole.points.size(); ++p) {
    expect_same_sweep(whole.points[p].sweep, resumed.points[p].sweep, c.grid.describe(static_cast<int>(p)));
    EXPECT_EQ(whole.points[p].run_ids, resumed.points[p].run_ids);
  }
  // A journal of another grid is refused rather than trusted.
  ParameterSweepConfig other = c;
  other.grid.axes[1].values = {-1.0, 0.1, 0.75};
  EXPECT_THROW(run_parameter_sweep(other, {}, &kept), InputError);
}

TEST(ParameterSweep, AGridPointWhoseProblemsFailIsMarkedAndTheRestGoOn) {
  // x0 = 1e300: every integration overflows at that point.
  ParameterSweepConfig c;
  c.base = double_integrator_base(50);
  c.grid.axes = {axis("x0.x1", SweptQuantity::kInitialState, 0, {1.0, 1e300})};
  const ParameterSweepOutcome o = run_parameter_sweep(c);
  ASSERT_EQ(o.points.size(), 2u);
  EXPECT_TRUE(o.points[0].sweep.reached);
  EXPECT_TRUE(o.points[0].policy.available);
  EXPECT_FALSE(o.points[1].sweep.reached);
  EXPECT_FALSE(o.points[1].policy.available);
  for (const TauResult& t : o.points[1].sweep.tasks) EXPECT_TRUE(t.status.failed());
}

TEST(ParameterGrid, RangesHoldTheValuesASpecWouldWrite) {
  const std::vector<double> v = linear_range(0.0, 10.0, 51);
  ASSERT_EQ(v.size(), 51u);
  EXPECT_EQ(v[23], 4.6);
  EXPECT_EQ(v.back(), 10.0);
  const std::vector<double> l = log_range(0.01, 100.0, 5);
  EXPECT_EQ(l.front(), 0.01);
  EXPECT_EQ(l[1], 0.1);
  EXPECT_EQ(l[2], 1.0);
  EXPECT_EQ(l.back(), 100.0);
  EXPECT_EQ(log_range(0.001, 1.0, 4), (std::vector<double>{0.001, 0.01, 0.1, 1.0}));
}

// A hand-made table of one axis: τ and one switch per grid point, all "+-".
PolicyTable two_point_table(double tau0, double tau1) {
  PolicyTable t;
  t.grid.axes = {axis("x0.x1", SweptQuantity::kInitialState, 0, {0.0, 1.0})};
  t.control_names = {"u"};
  t.lower = {-1.0};
  t.upper = {1.0};
  t.intervals = 10;
  t.phi_tolerance = 1e-4;
  for (int p = 0; p < 2; ++p) {
    PolicyEntry e;
    e.point = p;
    e.values = {static_cast<double>(p)};
    e.reached = true;
    e.tau_star = p == 0 ? tau0 : tau1;
    e.policy.available = e.policy.reached = true;
    e.policy.tau = e.tau_star;
    e.policy.intervals = 10;
    e.policy.controls = {{"+-", {0.5 * e.tau_star}, 1.0}};
    e.policy.u = bang_bang_control(e.policy.controls, t.lower, t.upper, e.tau_star, 10);
    t.entries.push_back(e);
  }
  return t;
}

TEST(PolicyRecall, InterpolatesLinearlyAndNeverReturnsANonPositiveTau) {
  const PolicyTable t = two_point_table(1.0, 0.4);
  RecalledPolicy r = recall_policy(t, {0.25}, {});
  EXPECT_EQ(r.method, RecallMethod::kInterpolated);
  EXPECT_DOUBLE_EQ(r.tau, 0.85);
  EXPECT_DOUBLE_EQ(r.controls[0].switches[0], 0.425);
  EXPECT_EQ(r.weights, (std::vector<double>{0.75, 0.25}));
  // Extrapolated to 3, τ would be −0.8: the nearest grid point instead, and why.
  r = recall_policy(t, {3.0}, {false, true});
  EXPECT_EQ(r.method, RecallMethod::kNearest);
  EXPECT_EQ(r.tau, 0.4);
  EXPECT_NE(r.note.find("tau would be -0.7999"), std::string::npos) << r.note;
  r = recall_policy(t, {1.5}, {false, true});
  EXPECT_EQ(r.method, RecallMethod::kExtrapolated);
  EXPECT_NEAR(r.tau, 0.1, 1e-15);
  EXPECT_THROW(recall_policy(t, {1.5}, {}), InputError);
  // A value within rounding of a grid value is that grid point.
  r = recall_policy(t, {1.0 + 1e-15}, {});
  EXPECT_EQ(r.method, RecallMethod::kGridPoint);
}

TEST(ParameterSweep, TheTasksControlsAreFreedOnceTheirPointIsDone) {
  const ParameterSweepOutcome o = run_parameter_sweep(x0_grid(50));
  for (const PointOutcome& p : o.points) {
    EXPECT_FALSE(p.policy.u.empty());
    for (const TauResult& t : p.sweep.tasks) EXPECT_EQ(t.u.capacity(), 0u);
  }
}

TEST(ParameterGrid, PointsRunRowMajorAndWriteTheirValuesIntoTheProblem) {
  ParameterSweepConfig c = x0_grid(50);
  c.grid.axes.push_back(axis("target.x1", SweptQuantity::kTarget, 0, {0.0, 0.1}));
  EXPECT_EQ(c.grid.size(), 18);
  EXPECT_EQ(c.grid.coordinates(0), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(c.grid.coordinates(1), (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(c.grid.coordinates(17), (std::vector<int>{2, 2, 1}));
  const TimeSweepConfig at = c.grid.config_at(c.base, 11);  // (1, 2, 1)
  EXPECT_EQ(at.problem.x0, (std::vector<double>{1.0, 0.75}));
  EXPECT_EQ(at.problem.target, (std::vector<double>{0.1, 0.0}));
  EXPECT_EQ(c.grid.describe(11), "x0.x1 = 1, x0.x2 = 0.75, target.x1 = 0.1");
}

TEST(ParameterGrid, BadGridsAreRefusedNamingTheField) {
  auto refused = [](ParameterSweepConfig c, const std::string& field) {
    try {
      c.validate();
      ADD_FAILURE() << "accepted; expected an error on " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  ParameterSweepConfig c = x0_grid(50);
  c.grid.axes[0].values = {};
  refused(c, "parameter_sweep.x0.x1");
  c = x0_grid(50);
  c.grid.axes[0].values = {1.0, std::nan("")};
  refused(c, "parameter_sweep.x0.x1");
  c = x0_grid(50);
  c.grid.axes[0].values = {1.0, 0.5};
  refused(c, "parameter_sweep.x0.x1");
  c = x0_grid(50);
  c.grid.axes[1] = c.grid.axes[0];
  refused(c, "parameter_sweep.x0.x1");
  c = x0_grid(50);
  c.grid.axes[0].index = 2;
  refused(c, "parameter_sweep.x0.x1");
  c = x0_grid(50);
  c.grid.axes = {axis("x0.x1", SweptQuantity::kInitialState, 0, linear_range(0, 1, 1001)),
                 axis("x0.x2", SweptQuantity::kInitialState, 1, linear_range(0, 1, 1001))};
  refused(c, "parameter_sweep");
  c.allow_large_grid = true;
  EXPECT_NO_THROW(c.validate());
}

TEST(SwitchingStructure, ReadsArcsSwitchesInsideIntervalsAndInteriorArcs) {
  const std::vector<double> lo{-1.0}, hi{1.0};
  // 10 intervals on [0, 1]: +1 for 3.25 intervals, then −1.
  std::vector<double> u(10, -1.0);
  for (int j = 0; j < 3; ++j) u[j] = 1.0;
  u[3] = 0.25 * 1.0 + 0.75 * -1.0;
  std::vector<ControlArcs> s = switching_structure(u, 10, lo, hi, 1.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].arcs, "+-");
  ASSERT_EQ(s[0].switches.size(), 1u);
  EXPECT_NEAR(s[0].switches[0], 0.325, 1e-15);
  EXPECT_DOUBLE_EQ(s[0].bang_fraction, 0.9);
  // And back: the bang-bang control of those arcs is u itself.
  const std::vector<double> back = bang_bang_control(s, lo, hi, 1.0, 10);
  for (int j = 0; j < 10; ++j) EXPECT_NEAR(back[j], u[j], 1e-14) << j;
  // Three intervals off the bounds are an interior arc, not a switch.
  std::vector<double> w(10, 1.0);
  for (int j = 4; j < 7; ++j) w[j] = 0.1;
  for (int j = 7; j < 10; ++j) w[j] = -1.0;
  s = switching_structure(w, 10, lo, hi, 1.0);
  EXPECT_EQ(s[0].arcs, "+0-");
  ASSERT_EQ(s[0].switches.size(), 2u);
  EXPECT_NEAR(s[0].switches[0], 0.4, 1e-15);
  EXPECT_NEAR(s[0].switches[1], 0.7, 1e-15);
  // A blip off the bound inside an arc is not a switch.
  std::vector<double> b(10, 1.0);
  b[5] = 0.5;
  s = switching_structure(b, 10, lo, hi, 1.0);
  EXPECT_EQ(s[0].arcs, "+");
  EXPECT_TRUE(s[0].switches.empty());
}

}  // namespace
}  // namespace attain
