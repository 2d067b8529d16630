#include "sweeps/parameter_sweep/policy_table.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

PolicyEntry make_policy_entry(const ParameterGrid& grid, const PointOutcome& o) {
  PolicyEntry e;
  e.point = o.point;
  e.values = grid.values(o.point);
  e.failed =
      std::all_of(o.sweep.tasks.begin(), o.sweep.tasks.end(), [](const TauResult& r) { return r.status.failed(); });
  e.reached = o.sweep.reached;
  e.tau_star = o.sweep.tau_star;
  e.bracket_lo = o.sweep.bracket_lo;
  e.bracket_hi = o.sweep.bracket_hi;
  e.phi_min = o.sweep.phi_min;
  e.tau_at_phi_min = o.sweep.tau_at_phi_min;
  e.tasks = static_cast<int>(o.sweep.tasks.size());
  e.message = o.sweep.message;
  e.policy = o.policy;
  return e;
}

std::string_view to_string(RecallMethod m) {
  switch (m) {
    case RecallMethod::kGridPoint:
      return "grid point";
    case RecallMethod::kNearest:
      return "nearest";
    case RecallMethod::kInterpolated:
      return "interpolated";
    case RecallMethod::kExtrapolated:
      return "extrapolated";
  }
  return "?";
}

namespace {

// Where a value sits on one axis: between values lo and hi (equal: on a value),
// a fraction t of the way (beyond [0, 1] when extrapolating).
struct AxisPosition {
  int lo = 0, hi = 0;
  double t = 0.0;
};

// A value within rounding of a grid value is that grid value (0.01 typed for a
// log axis's 0.009999999999999998, say).
bool same_value(double g, double x) { return g == x || std::abs(g - x) <= 1e-12 * std::max(std::abs(g), std::abs(x)); }

AxisPosition locate(const SweptAxis& axis, double x) {
  const std::vector<double>& v = axis.values;
  const auto exact = std::find_if(v.begin(), v.end(), [x](double g) { return same_value(g, x); });
  if (exact != v.end() || v.size() == 1) {
    const int i = exact != v.end() ? static_cast<int>(exact - v.begin()) : 0;
    return {i, i, 0.0};
  }
  const int k = std::clamp(static_cast<int>(std::upper_bound(v.begin(), v.end(), x) - v.begin()) - 1, 0,
                           static_cast<int>(v.size()) - 2);
  // A log axis is interpolated in log x: its values are evenly spaced there.
  auto f = [&](double y) { return axis.spacing == AxisSpacing::kLog ? std::log(y) : y; };
  return {k, k + 1, (f(x) - f(v[k])) / (f(v[k + 1]) - f(v[k]))};
}

int point_of(const ParameterGrid& grid, const std::vector<int>& coordinates) {
  std::int64_t p = 0;
  for (std::size_t a = 0; a < grid.axes.size(); ++a)
    p = p * static_cast<std::int64_t>(grid.axes[a].values.size()) + coordinates[a];
  return static_cast<int>(p);
}

std::string describe(const PolicyTable& table, int point) {
  const PolicyEntry& e = table.entries[static_cast<std::size_t>(point)];
  return table.grid.describe(point) + " (" + (e.policy.available ? structure_text(e.policy.controls) : "no policy") +
         ")";
}

// Why the policy at `point` cannot be interpolated, or empty.
std::string unusable(const PolicyTable& table, int point) {
  const PolicyEntry& e = table.entries[static_cast<std::size_t>(point)];
  const std::string where = "grid point " + table.grid.describe(point);
  if (!e.policy.available) return where + " has no policy (" + e.message + ")";
  if (!e.reached) return where + " does not reach the target";
  if (!e.policy.bang_bang()) return where + " has an interior arc (" + structure_text(e.policy.controls) + ")";
  return {};
}

}  // namespace

std::vector<std::pair<int, int>> structure_changes(const PolicyTable& table) {
  std::vector<std::pair<int, int>> out;
  const auto& axes = table.grid.axes;
  const auto points = static_cast<int>(table.entries.size());
  for (int p = 0; p < points; ++p) {
    const Policy& a = table.entries[static_cast<std::size_t>(p)].policy;
    if (!a.available) continue;
    const std::vector<int> c = table.grid.coordinates(p);
    for (std::size_t k = 0; k < axes.size(); ++k) {
      if (c[k] + 1 >= static_cast<int>(axes[k].values.size())) continue;
      std::vector<int> next = c;
      ++next[k];
      const int q = point_of(table.grid, next);
      const Policy& b = table.entries[static_cast<std::size_t>(q)].policy;
      if (b.available && structure_text(a.controls) != structure_text(b.controls)) out.emplace_back(p, q);
    }
  }
  return out;
}

RecalledPolicy recall_policy(const PolicyTable& table, const std::vector<double>& at, const RecallOptions& options) {
  const std::vector<SweptAxis>& axes = table.grid.axes;
  if (at.size() != axes.size()) {
    std::string names;
    for (const auto& a : axes) names += (names.empty() ? "" : ", ") + a.name;
    throw InputError("--at", std::to_string(at.size()) + " value(s) given; the grid has " +
                                 std::to_string(axes.size()) + " axis/axes: " + names);
  }
  ATTAIN_ASSERT(static_cast<std::int64_t>(table.entries.size()) == table.grid.size(), "one entry per grid point");
  RecalledPolicy r;
  r.at = at;
  std::vector<AxisPosition> pos;
  bool outside = false, on_grid = true;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::vector<double>& v = axes[a].values;
    const std::string field = "--at " + axes[a].name;
    if (!std::isfinite(at[a])) throw InputError(field, format_number(at[a]) + " is not a finite number");
    if ((at[a] < v.front() && !same_value(v.front(), at[a])) || (at[a] > v.back() && !same_value(v.back(), at[a]))) {
      if (!options.extrapolate)
        throw InputError(field, format_number(at[a]) + " is outside the grid [" + format_number(v.front()) + ", " +
                                    format_number(v.back()) + "]; pass --extrapolate to extrapolate from its edge");
      outside = true;
    }
    if (axes[a].spacing == AxisSpacing::kLog && at[a] <= 0.0)
      throw InputError(field, format_number(at[a]) + " cannot be reached on a log axis");
    pos.push_back(locate(axes[a], at[a]));
    on_grid = on_grid && pos.back().lo == pos.back().hi && same_value(v[pos.back().lo], at[a]);
  }

  std::vector<int> nearest_coordinates;
  for (const AxisPosition& p : pos) nearest_coordinates.push_back(p.t <= 0.5 ? p.lo : p.hi);
  const int nearest = point_of(table.grid, nearest_coordinates);
  auto use_nearest = [&](std::string note) {
    const PolicyEntry& e = table.entries[static_cast<std::size_t>(nearest)];
    if (!e.policy.available)
      throw InputError("--at", "the nearest grid point, " + table.grid.describe(nearest) +
                                   ", has no policy: " + e.message + (note.empty() ? "" : " (" + note + ")"));
    r.method = on_grid ? RecallMethod::kGridPoint : RecallMethod::kNearest;
    r.points = {nearest};
    r.weights = {1.0};
    r.reached = e.reached;
    r.polished = e.policy.polished;
    r.tau = e.policy.tau;
    r.controls = e.policy.controls;
    r.intervals = e.policy.intervals;
    r.u = e.policy.u;
    r.note = std::move(note);
    return r;
  };
  if (on_grid) return use_nearest("");
  if (options.nearest) return use_nearest("the nearest grid point, as asked");

  // The corners of the cell around `at`, with multilinear weights.
  std::vector<std::size_t> moving;
  for (std::size_t a = 0; a < pos.size(); ++a)
    if (pos[a].lo != pos[a].hi) moving.push_back(a);
  // Off the grid only along axes of one value: nothing to interpolate along.
  if (moving.empty()) return use_nearest("the grid has one value on the axis asked off it");
  std::vector<int> corners;
  std::vector<double> weights;
  for (std::size_t mask = 0; mask < (std::size_t{1} << moving.size()); ++mask) {
    std::vector<int> c;
    for (const AxisPosition& p : pos) c.push_back(p.lo);
    double w = 1.0;
    for (std::size_t k = 0; k < moving.size(); ++k) {
      const AxisPosition& p = pos[moving[k]];
      const bool upper = ((mask >> k) & 1U) != 0;
      c[moving[k]] = upper ? p.hi : p.lo;
      w *= upper ? p.t : 1.0 - p.t;
    }
    corners.push_back(point_of(table.grid, c));
    weights.push_back(w);
  }
  for (int c : corners)
    if (std::string why = unusable(table, c); !why.empty()) return use_nearest("not interpolated: " + why);
  const Policy& first = table.entries[static_cast<std::size_t>(corners[0])].policy;
  for (int c : corners) {
    const Policy& p = table.entries[static_cast<std::size_t>(c)].policy;
    bool same = p.controls.size() == first.controls.size();
    for (std::size_t k = 0; same && k < p.controls.size(); ++k) same = p.controls[k].arcs == first.controls[k].arcs;
    if (!same)
      return use_nearest("not interpolated: the switching structure changes between " + describe(table, corners[0]) +
                         " and " + describe(table, c));
  }

  r.method = outside ? RecallMethod::kExtrapolated : RecallMethod::kInterpolated;
  r.points = corners;
  r.weights = weights;
  r.reached = true;
  r.polished = std::all_of(corners.begin(), corners.end(),
                           [&](int c) { return table.entries[static_cast<std::size_t>(c)].policy.polished; });
  r.intervals = table.intervals;
  r.tau = 0.0;
  r.controls = first.controls;
  for (auto& c : r.controls) std::fill(c.switches.begin(), c.switches.end(), 0.0);
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Policy& p = table.entries[static_cast<std::size_t>(corners[i])].policy;
    r.tau += weights[i] * p.tau;
    for (std::size_t k = 0; k < p.controls.size(); ++k)
      for (std::size_t s = 0; s < p.controls[k].switches.size(); ++s)
        r.controls[k].switches[s] += weights[i] * p.controls[k].switches[s];
  }
  // Extrapolation can push τ below zero, and switches out of order or past τ.
  if (!(r.tau > 0.0))
    return use_nearest("not " + std::string(to_string(r.method)) + ": tau would be " + format_number(r.tau));
  for (const ControlArcs& c : r.controls)
    for (std::size_t s = 0; s < c.switches.size(); ++s) {
      const double before = s == 0 ? 0.0 : c.switches[s - 1];
      if (!(c.switches[s] > before) || !(c.switches[s] < r.tau))
        return use_nearest("not " + std::string(to_string(r.method)) +
                           ": the switching times would leave their order in [0, tau]");
    }
  r.u = bang_bang_control(r.controls, table.lower, table.upper, r.tau, r.intervals);
  for (auto& c : r.controls) c.bang_fraction = 1.0;
  return r;
}

RecalledPolicy polish_recall(RecalledPolicy r, const TerminalProblemData& problem, const PolishOptions& options) {
  if (!r.reached || r.controls.empty()) return r;
  const TerminalProblemData d = TerminalProblem::validated(problem);
  bool bang = true;
  for (const ControlArcs& c : r.controls) bang = bang && !c.arcs.empty() && c.arcs.find('0') == std::string::npos;
  if (!bang) {
    r.polish = "skipped: the recalled control has an interior arc";
    return r;
  }
  const PolishResult p = polish_structure(d, bang_bang_of(r.controls, d.lower, d.upper, r.tau), options);
  if (!p.polished) {
    r.polish = p.status;
    return r;
  }
  if (!p.certificate.certified) {
    r.polish = "polished, not certified: " + p.certificate.verdict;
    return r;
  }
  r.recalled_tau = r.tau;
  r.recalled_controls = r.controls;
  r.polished_here = true;
  r.polish = "polished and certified";
  r.tau = p.tau;
  r.controls = arcs_of(p.control, d.lower, d.upper);
  r.u = bang_bang_control(r.controls, d.lower, d.upper, r.tau, r.intervals);
  return r;
}

}  // namespace attain
