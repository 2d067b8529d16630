#include "io/store/kinds/parameter_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/store/enumerations.hpp"
#include "io/store/h5.hpp"
#include "io/store/seal.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::size_t kArcsWidth = 256;
constexpr std::size_t kMessageWidth = 600;

void put(const std::vector<double>& v, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i) out[i] = i < v.size() ? v[i] : kNaN;
}

}  // namespace

Schema<PointTauResult> point_tau_result_schema(const SweepDims& dims, int axes, bool with_controls) {
  using R = PointTauResult;
  const auto d = static_cast<std::size_t>(axes);
  const Schema<TauResult> base = tau_result_schema(dims);
  Schema<R> s;
  s.push_back(derived_column<R>(base.front()));  // task_id: the run-wide id, first (the journal's row marker)
  s.front().description = "stable run-wide id: the order in which the pooled rounds took the task";
  s.push_back(int_column<R>(
      "point", "the grid point (row-major over the axes)", [](const R& r) { return r.point; },
      [](R& r, int v) { r.point = v; }));
  s.push_back(int_column<R>(
      "point_task", "the task's id in its grid point's own sweep (task_id of the single sweep)",
      [](const R& r) { return r.point_task; }, [](R& r, int v) { r.point_task = v; }));
  s.push_back(array_column<R>(
      "values", "the grid point's swept values, one per axis", {d},
      [d](const R& r, double* out) { put(r.values, d, out); },
      [d](R& r, const double* in) { r.values.assign(in, in + d); }));
  for (std::size_t k = 1; k < base.size(); ++k)
    if (with_controls || base[k].name != "controls") s.push_back(derived_column<R>(base[k]));
  return s;
}

JournalHeader parameter_sweep_journal_header(const std::string& spec_text, const std::string& model,
                                             const std::string& strategy, const std::string& method,
                                             const SweepDims& dims, int axes, bool trace) {
  JournalHeader h = sweep_journal_header(spec_text, model, strategy, method, dims, trace);
  h.kind = "parameter_sweep_journal";
  h.sizes.emplace_back("grid_axes", axes);
  return h;
}

ParameterSweepJournal::Contents read_parameter_sweep_journal(const std::string& path) {
  return ParameterSweepJournal::read(path, parameter_sweep_journal_header("", "", "", "", {}, 0),
                                     "parameter sweep journal", [](const JournalHeader& h) {
                                       return point_tau_result_schema({static_cast<int>(h.size("num_states")),
                                                                       static_cast<int>(h.size("num_controls")),
                                                                       static_cast<int>(h.size("full_intervals"))},
                                                                      static_cast<int>(h.size("grid_axes")));
                                     });
}

Schema<PolicyEntry> policy_schema(const SweepDims& dims, const std::vector<std::string>& control_names, int axes,
                                  const std::vector<int>& switches) {
  using E = PolicyEntry;
  const auto d = static_cast<std::size_t>(axes);
  const auto n = static_cast<std::size_t>(dims.num_states);
  const auto m = static_cast<std::size_t>(dims.num_controls);
  const auto N = static_cast<std::size_t>(dims.full_intervals);
  auto controls_of = [m](E& e) -> std::vector<ControlArcs>& {
    e.policy.controls.resize(m);
    return e.policy.controls;
  };
  Schema<E> s;
  s.push_back(int_column<E>(
      "point", "the grid point (row-major over the axes)", [](const E& e) { return e.point; },
      [](E& e, int v) { e.point = v; }));
  s.push_back(array_column<E>(
      "values", "the grid point's swept values, one per axis", {d},
      [d](const E& e, double* out) { put(e.values, d, out); },
      [d](E& e, const double* in) { e.values.assign(in, in + d); }));
  s.push_back(int_column<E>(
      "failed", "1: every terminal problem of the point failed (no policy)",
      [](const E& e) { return e.failed ? 1 : 0; }, [](E& e, int v) { e.failed = v != 0; }));
  s.push_back(int_column<E>(
      "reached", "1: the target is reached; tau_star is the minimum time", [](const E& e) { return e.reached ? 1 : 0; },
      [](E& e, int v) { e.reached = v != 0; }));
  auto number = [&s](const char* name, const char* what, double E::*field) {
    s.push_back(double_column<E>(
        name, what, [field](const E& e) { return e.*field; }, [field](E& e, double v) { e.*field = v; }));
  };
  number("tau_star", "the minimum time (NaN: not reached)", &E::tau_star);
  number("bracket_lo", "phi > phi_tolerance here ...", &E::bracket_lo);
  number("bracket_hi", "... and <= phi_tolerance here", &E::bracket_hi);
  number("phi_min", "m0: the least distance to the target found", &E::phi_min);
  number("tau_at_phi_min", "tau0: the first time at which it is found", &E::tau_at_phi_min);
  s.push_back(int_column<E>(
      "task_count", "terminal problems solved for this point (its rows in /policy/tasks)",
      [](const E& e) { return e.tasks; }, [](E& e, int v) { e.tasks = v; }));
  s.push_back(string_column<E>(
      "message", "the point's outcome in words", kMessageWidth, [](const E& e) { return e.message; },
      [](E& e, const std::string& v) { e.message = v; }));
  s.push_back(double_column<E>(
      "answer_tau_star",
      "the answer: the polished tau* where its certificate holds (polished = 1), else the grid's tau_star (NaN: "
      "not reached)",
      [](const E& e) { return e.policy.available && e.policy.polished ? e.policy.tau : e.tau_star; },
      [](E&, double) {}));
  s.back().added_later = true;  // with the polish of every point (files before it: not polished)
  s.push_back(int_column<E>(
      "polished",
      "1: policy_tau and the switching times are the polished and certified tau* and switching times (the stored "
      "control is the bang-bang control they give on N intervals); 0: the grid solution's",
      [](const E& e) { return e.policy.available && e.policy.polished ? 1 : 0; },
      [](E& e, int v) { e.policy.polished = v != 0; }));
  s.back().added_later = true;
  s.push_back(string_column<E>(
      "polish", "how the point's polish ended, in words", kMessageWidth, [](const E& e) { return e.policy.polish; },
      [](E& e, const std::string& v) { e.policy.polish = v; }));
  s.back().added_later = true;
  s.push_back(double_column<E>(
      "policy_tau", "the final time of the stored control: tau* (reached; polished when polished = 1) or tau0",
      [](const E& e) { return e.policy.available ? e.policy.tau : kNaN; },
      [](E& e, double v) {
        e.policy.available = std::isfinite(v);
        e.policy.reached = e.reached;
        e.policy.tau = v;
      }));
  s.push_back(double_column<E>(
      "policy_phi", "phi of the stored control", [](const E& e) { return e.policy.available ? e.policy.phi : kNaN; },
      [](E& e, double v) { e.policy.phi = v; }));
  s.push_back(array_column<E>(
      "final_state", "x(tau) under the stored control", {n},
      [n](const E& e, double* out) { put(e.policy.final_state, n, out); },
      [n](E& e, const double* in) {
        if (e.policy.available) e.policy.final_state.assign(in, in + n);
      }));
  s.push_back(array_column<E>(
      "controls", "the optimal control at policy_tau, N x m (NaN: no policy)", {N, m},
      [N, m](const E& e, double* out) { put(e.policy.u, N * m, out); },
      [N, m](E& e, const double* in) {
        if (!e.policy.available) return;
        e.policy.u.assign(in, in + N * m);
        e.policy.intervals = static_cast<int>(N);
      }));
  for (std::size_t c = 0; c < m; ++c) {
    const std::string& name = control_names[c];
    const auto width = static_cast<std::size_t>(switches[c]);
    s.push_back(string_column<E>(
        "arcs_" + name,
        "control " + name + "'s switching structure: + upper bound, - lower bound, 0 interior arc (empty: no policy)",
        kArcsWidth, [c](const E& e) { return e.policy.available ? e.policy.controls[c].arcs : std::string(); },
        [c, controls_of](E& e, const std::string& v) { controls_of(e)[c].arcs = v; }));
    s.push_back(array_column<E>(
        "switches_" + name, "control " + name + "'s switching times, in order (NaN-padded)", {width},
        [c, width](const E& e, double* out) {
          put(e.policy.available ? e.policy.controls[c].switches : std::vector<double>{}, width, out);
        },
        [c, width, controls_of](E& e, const double* in) {
          ControlArcs& a = controls_of(e)[c];
          const std::size_t k = a.arcs.empty() ? 0 : std::min(width, a.arcs.size() - 1);
          a.switches.assign(in, in + k);
        }));
  }
  s.push_back(array_column<E>(
      "bang_fraction", "per control: the share of intervals on a bound", {m},
      [m](const E& e, double* out) {
        for (std::size_t c = 0; c < m; ++c) out[c] = e.policy.available ? e.policy.controls[c].bang_fraction : kNaN;
      },
      [m, controls_of](E& e, const double* in) {
        for (std::size_t c = 0; c < m; ++c) controls_of(e)[c].bang_fraction = in[c];
      }));
  s.push_back(array_column<E>(
      "sign_agreement", "per control: the minimum principle's sign check (eqs. 3.2-3.3)", {m},
      [m](const E& e, double* out) { put(e.policy.sign_agreement, m, out); },
      [m](E& e, const double* in) { e.policy.sign_agreement.assign(in, in + m); }));
  return s;
}

namespace {

// /policy's attributes.
struct PolicyAttributes {
  std::vector<std::string> axes;
  std::vector<double> switch_columns;
  int points = 0, points_reached = 0, points_failed = 0, rounds = 0, concurrent_points = 0;
  SweepSettings settings;
};
const AttributeSchema<PolicyAttributes>& policy_attributes_schema() {
  using A = PolicyAttributes;
  static const AttributeSchema<A> schema = [] {
    AttributeSchema<A> s = {
        attr<A>("axes", "the swept quantities' names, in the order of the values' columns", &A::axes),
        attr<A>("switch_columns", "per control: the width of switches_<control> (the most switches at any point)",
                &A::switch_columns),
        attr<A>("points", "the grid points", &A::points),
        attr<A>("points_reached", "grid points at which the target is reached", &A::points_reached),
        attr<A>("points_failed", "grid points whose every terminal problem failed", &A::points_failed),
        attr<A>("rounds", "the pooled rounds of the run", &A::rounds),
        attr<A>("concurrent_points", "grid points whose sweeps ran at once", &A::concurrent_points),
    };
    for (const Attribute<SweepSettings>& a : sweep_settings_schema("tau_points")) s.push_back(nested(a, &A::settings));
    return s;
  }();
  return schema;
}

// An axis dataset's attributes (/policy/axes/<name>).
struct AxisAttributes {
  std::string quantity;
  int index = 0;
  std::string spacing, unit;
};
const AttributeSchema<AxisAttributes>& axis_schema() {
  using A = AxisAttributes;
  static const AttributeSchema<A> schema = {
      attr<A>("quantity", "what is swept: parameter, x0 or target", &A::quantity),
      attr<A>("index", "its index among the model's parameters or states", &A::index),
      attr<A>("spacing", "listed, linear or log", &A::spacing),
      attr<A>("unit", "its unit", &A::unit),
  };
  return schema;
}

}  // namespace

void write_parameter_sweep_file(const std::string& path, const ParameterSweepConfig& config, const SpecCopy& spec,
                                const RunInfo& run, const ParameterSweepOutcome& outcome) {
  H5::Exception::dontPrint();
  const ModelInfo& info = config.base.problem.model->info();
  const int n = info.num_states(), m = info.num_controls();
  const int N = config.base.problem.grid.intervals;
  const ParameterGrid& grid = config.grid;
  const int d = static_cast<int>(grid.axes.size());

  // The terminal problems' table dominates; the policy table repeats a point's controls.
  const auto task_schema = tau_result_schema({n, m, N});
  std::uintmax_t raw = std::uintmax_t{1} << 20;
  for (const PointOutcome& p : outcome.points) raw += 2 * raw_bytes(task_schema, p.sweep.tasks);
  H5::H5File file = create_results_file(path, raw);
  H5::Group root = file.openGroup("/");
  write_provenance(root, "parameter_sweep", info, spec.text, spec.path, run, attribute_entries(sweep_problem_schema()));
  // The base problem; the grid writes its values in.
  write_attributes(root, sweep_problem_schema(), sweep_problem_attributes(config.base.problem), false);
  std::vector<std::string> names;
  for (const auto& c : info.controls) names.push_back(c.name);

  H5::Group g = file.createGroup("/policy");
  PolicyAttributes pa;
  for (const SweptAxis& a : grid.axes) pa.axes.push_back(a.name);
  H5::Group ag = g.createGroup("axes");
  for (const SweptAxis& a : grid.axes) {
    h5::write(ag, a.name, a.values, {static_cast<hsize_t>(a.values.size())});
    H5::DataSet ds = ag.openDataSet(a.name);
    write_attributes_only(
        ds, axis_schema(),
        AxisAttributes{std::string(to_string(a.quantity)), a.index, std::string(to_string(a.spacing)), a.unit});
  }

  std::vector<PolicyEntry> entries;
  std::vector<int> switches(static_cast<std::size_t>(m), 0);
  for (const PointOutcome& p : outcome.points) {
    entries.push_back(make_policy_entry(grid, p));
    if (p.policy.available)
      for (int c = 0; c < m; ++c)
        switches[c] = std::max(switches[c], static_cast<int>(p.policy.controls[c].switches.size()));
  }
  write_table(g, policy_schema({n, m, N}, names, d, switches), entries);
  pa.switch_columns.assign(switches.begin(), switches.end());
  const TimeSweepConfig& c = config.base;
  for (const PolicyEntry& e : entries) pa.points_reached += e.reached ? 1 : 0, pa.points_failed += e.failed ? 1 : 0;
  pa.points = static_cast<int>(entries.size());
  pa.rounds = outcome.rounds;
  pa.concurrent_points = config.concurrent_points;
  pa.settings = sweep_settings(c);
  write_attributes(g, policy_attributes_schema(), pa);

  // Every terminal problem, grouped by grid point (the φ(τ) curve of point p: rows with point = p).
  std::vector<PointTauResult> rows;
  for (const PointOutcome& p : outcome.points)
    for (std::size_t k = 0; k < p.sweep.tasks.size(); ++k) {
      PointTauResult r;
      static_cast<TauResult&>(r) = p.sweep.tasks[k];
      r.point_task = r.id;
      r.id = p.run_ids[k];
      r.point = p.point;
      r.values = grid.values(p.point);
      rows.push_back(std::move(r));
    }
  H5::Group tg = file.createGroup("/policy/tasks");
  write_table(tg, point_tau_result_schema({n, m, N}, d, false), rows);
  write_stop_reasons(file);

  file.flush(H5F_SCOPE_GLOBAL);
  file.close();
}

PolicyFile read_policy_file(const std::string& path) {
  H5::Exception::dontPrint();
  PolicyFile f;
  H5::H5File file;
  try {
    file.openFile(path, H5F_ACC_RDONLY);
  } catch (const H5::Exception&) {
    throw InputError("cannot open '" + path + "' as an HDF5 results file");
  }
  H5::Group root = file.openGroup("/");
  const Provenance p = read_provenance(file, "parameter_sweep", "/policy", "a parameter sweep's",
                                       "`attain sweep` on a spec with [parameter_sweep]");
  f.provenance = p;
  f.model = p.model;
  f.spec_text = p.spec;
  f.spec_path = p.spec_path;
  SweepProblemAttributes problem;
  read_attributes(root, sweep_problem_schema(), problem);
  PolicyTable& t = f.table;
  t.control_names = problem.control_names;
  t.lower = problem.control_lower;
  t.upper = problem.control_upper;
  H5::Group g = file.openGroup("/policy");
  PolicyAttributes pa;
  read_attributes(g, policy_attributes_schema(), pa);
  t.intervals = pa.settings.full_intervals;
  t.phi_tolerance = pa.settings.phi_tolerance;
  H5::Group ag = g.openGroup("axes");
  for (const std::string& name : pa.axes) {
    SweptAxis a;
    a.name = name;
    a.values = h5::read_doubles(ag, name);
    AxisAttributes aa;
    read_attributes(ag.openDataSet(name), axis_schema(), aa);
    a.quantity = aa.quantity == "x0"       ? SweptQuantity::kInitialState
                 : aa.quantity == "target" ? SweptQuantity::kTarget
                                           : SweptQuantity::kParameter;
    a.index = aa.index;
    a.spacing = aa.spacing == "log"      ? AxisSpacing::kLog
                : aa.spacing == "linear" ? AxisSpacing::kLinear
                                         : AxisSpacing::kListed;
    a.unit = aa.unit;
    t.grid.axes.push_back(std::move(a));
  }
  const std::vector<double>& widths = pa.switch_columns;
  const int m = static_cast<int>(t.control_names.size());
  if (static_cast<int>(widths.size()) != m || static_cast<int>(t.lower.size()) != m ||
      static_cast<int>(t.upper.size()) != m || t.intervals < 1 || t.grid.axes.empty())
    throw InputError("the results file '" + path + "' is inconsistent: its policy table's sizes do not agree");
  const std::vector<double>& x0 = problem.x0;
  const std::vector<int> switches(widths.begin(), widths.end());
  t.entries = read_table(g, policy_schema({static_cast<int>(x0.size()), m, t.intervals}, t.control_names,
                                          static_cast<int>(t.grid.axes.size()), switches));
  if (static_cast<std::int64_t>(t.entries.size()) != t.grid.size())
    throw InputError("the results file '" + path + "' is inconsistent: " + std::to_string(t.entries.size()) +
                     " policy rows for a grid of " + std::to_string(t.grid.size()) + " points");
  return f;
}

}  // namespace attain::store
