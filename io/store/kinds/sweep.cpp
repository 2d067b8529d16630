#include "io/store/kinds/sweep.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "attain_version.hpp"
#include "engine/errors.hpp"
#include "io/store/enumerations.hpp"
#include "io/store/h5.hpp"
#include "io/store/seal.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

const AttributeSchema<SweepProblemAttributes>& sweep_problem_schema() {
  using A = SweepProblemAttributes;
  static const AttributeSchema<A> schema = {
      attr<A>("control_names", "the controls' names", &A::control_names),
      attr<A>("control_units", "the controls' units", &A::control_units),
      attr<A>("control_lower", "the controls' lower bounds", &A::control_lower),
      attr<A>("control_upper", "the controls' upper bounds", &A::control_upper),
      attr<A>("x0", "the initial state", &A::x0),
      attr<A>("target", "the target state x_d", &A::target),
      attr<A>("weights", "the weights W of the terminal cost ½‖W(x(τ) − x_d)‖²", &A::weights),
  };
  return schema;
}

SweepProblemAttributes sweep_problem_attributes(const TerminalProblemData& d) {
  SweepProblemAttributes a;
  for (const auto& c : d.model->info().controls) a.control_names.push_back(c.name), a.control_units.push_back(c.unit);
  a.control_lower = d.lower;
  a.control_upper = d.upper;
  a.x0 = d.x0;
  a.target = d.target;
  a.weights = d.weights;
  return a;
}

AttributeSchema<SweepSettings> sweep_settings_schema(const std::string& points_name) {
  using S = SweepSettings;
  return {
      attr<S>("tau_min", "the smallest final time of the grid", &S::tau_min),
      attr<S>("tau_max", "the largest final time of the grid", &S::tau_max),
      attr<S>(points_name, "the grid's final times", &S::points),
      attr<S>("phi_tolerance", "phi at or below which the target counts as reached", &S::phi_tolerance),
      attr<S>("refine_to", "the bracket's width at which the k-section stops", &S::refine_to),
      attr<S>("strategy", "grid or thesis", &S::strategy),
      attr<S>("method", "the terminal problems' optimiser: lm, lbfgs or cg", &S::method),
      attr<S>("trace", "on: every task's iterations are kept (trace, trace_offsets)", &S::trace),
      attr<S>("full_intervals", "N, the control intervals of the spec", &S::full_intervals),
  };
}

SweepSettings sweep_settings(const TimeSweepConfig& c) {
  SweepSettings s;
  s.tau_min = c.tau_min;
  s.tau_max = c.tau_max;
  s.points = c.points;
  s.phi_tolerance = c.phi_tolerance;
  s.refine_to = c.refine_to;
  s.strategy = std::string(to_string(c.strategy));
  s.method = std::string(to_string(c.solve.method));
  s.trace = trace_setting(c.solve.optimizer.record_trace).second;
  s.full_intervals = c.problem.grid.intervals;
  return s;
}

const AttributeSchema<SweepAttributes>& sweep_attributes_schema() {
  using A = SweepAttributes;
  static const AttributeSchema<A> schema = [] {
    AttributeSchema<A> s = {
        attr<A>("tau_star", "the grid's tau*: the first tau at which phi <= phi_tolerance (NaN: not reached)",
                &A::tau_star),
        attr<A>("reached", "1 when the target is reached in [tau_min, tau_max]", &A::reached),
        attr<A>("phi_min", "m0: the least phi over the sweep", &A::phi_min),
        attr<A>("tau_at_phi_min", "tau0: the first tau where phi_min is attained", &A::tau_at_phi_min),
        attr<A>("bracket_lo", "the final bracket's lower end (phi above the tolerance)", &A::bracket_lo),
        attr<A>("bracket_hi", "the final bracket's upper end (reached)", &A::bracket_hi),
        attr<A>("optimal_task", "the task at tau* (or tau0), whose control is /sweep/optimal", &A::optimal_task),
        attr<A>("message", "the outcome in words", &A::message),
        attr<A>("answer_tau_star",
                "the answer: the polished tau* where its certificate holds, else the grid's tau_star (NaN: not "
                "reached)",
                &A::answer_tau_star),
        attr<A>("answer", "where answer_tau_star comes from: polished and certified, the grid's, or not reached",
                &A::answer),
    };
    // The settings, nested: each of their attributes on the same group.
    for (const Attribute<SweepSettings>& a : sweep_settings_schema("points")) s.push_back(nested(a, &A::settings));
    return s;
  }();
  return schema;
}

namespace {

struct TrajectoryAttributes {
  double tau = 0;
  std::vector<double> bang_fraction, sign_agreement;
};
const AttributeSchema<TrajectoryAttributes>& trajectory_schema() {
  using T = TrajectoryAttributes;
  static const AttributeSchema<T> schema = {
      attr<T>("tau", "the final time of this solution", &T::tau),
      attr<T>("bang_fraction", "per control: the share of intervals on a bound", &T::bang_fraction),
      attr<T>("sign_agreement",
              "per control: the share of intervals where the control sits on the bound the switching function's "
              "sign picks (eqs. 3.2-3.3; NaN: no costate)",
              &T::sign_agreement),
  };
  return schema;
}

// /sweep/polished: the polish's outcome, and when it polished, its certificate.
const AttributeSchema<PolishResult>& polished_schema() {
  using P = PolishResult;
  using C = PolishCertificate;
  const auto polished = [](const P& p) { return p.polished; };
  // A certificate's member, written only for a polished tau*.
  const auto cert = [polished](auto member, std::string name, std::string description) {
    Attribute<P> a = nested(attr<C>(std::move(name), std::move(description), member), &P::certificate);
    a.present = polished;
    return a;
  };
  static const AttributeSchema<P> schema = {
      attr<P>("status", "polished, skipped: <why>, or failed: <why>", &P::status),
      Attribute<P>{
          "outcome", AttributeType::kInt, "how the polish ended, by code (/enumerations/polish_outcome)",
          [](const P& p) { return AttributeValue(static_cast<long long>(p.outcome)); },
          [](P& p, const AttributeValue& v) { p.outcome = static_cast<PolishOutcome>(std::get<long long>(v)); }},
      attr<P>("polished", "1 when tau* was polished by switching times", &P::polished),
      attr<P>("tau_star", "the polished tau* (NaN: not polished)", &P::tau),
      attr<P>("grid_tau_star", "the sweep's own tau*", &P::grid_tau),
      attr<P>("from_task", "the sweep task whose switching structure was polished", &P::from_task),
      attr<P>("iterations", "Newton iterations", &P::iterations),
      attr<P>("residual", "norm(W (x(tau) - x_d)) by the polishing integrator", &P::residual),
      attr<P>("seconds", "the polish's wall time", &P::seconds),
      cert(&C::certified, "certified", "1 when every check of the certificate holds"),
      cert(&C::verdict, "verdict", "the certificate in words: what holds, or what failed"),
      cert(&C::integrator, "independent_integrator", "the integrator that re-simulates the polished control"),
      cert(&C::independent_distance, "independent_distance", "norm(W (x(tau) - x_d)) by that integrator"),
      cert(&C::integrator_difference, "integrator_difference",
           "norm of the difference of x(tau) between the two integrators"),
      cert(&C::condition, "condition", "the largest over the smallest singular value of dr/d(s, tau)"),
      cert(&C::rank, "rank", "the rank of dr/d(s, tau)"),
      cert(&C::unknowns, "unknowns", "switching times and tau"),
      cert(&C::isolated, "isolated", "1: the solution is isolated (full column rank, or tau strictly least)"),
      cert(&C::reduced_hessian_min, "reduced_hessian_min",
           "more unknowns than equations: the least eigenvalue of the Lagrangian's Hessian on the null space"),
      cert(&C::multiplier_residual, "multiplier_residual", "norm(J^T mu + e_tau) (0 at a stationary point)"),
      cert(&C::abnormal, "abnormal", "1: the multiplier has psi0 = 0 (a tangential approach)"),
      cert(&C::hamiltonian_deviation, "hamiltonian_deviation",
           "max abs(1 + psi^T f) / (1 + max abs(psi^T f)) (0 for an autonomous model)"),
      cert(&C::shorter_tau, "shorter_tau", "tau*(1 - 1e-3), where the same structure must miss the target"),
      cert(&C::shorter_tau_distance, "shorter_tau_distance", "the nearest the structure gets there"),
      cert(&C::sign_agreement, "sign_agreement",
           "per control: the share of samples on the bound the switching function's sign picks"),
      cert(&C::worst_sign_violation, "worst_sign_violation",
           "per control: the largest wrong-signed abs(sigma_j) / max abs(sigma_j)"),
      cert(&C::switching_function_at_switches, "switching_function_at_switches",
           "per control: max abs(sigma_j(s)) / max abs(sigma_j) at its switches"),
      Attribute<P>{"singular_control", AttributeType::kDoubles,
                   "per control: 1 if its switching function vanishes on the whole horizon",
                   [](const P& p) {
                     return AttributeValue(
                         std::vector<double>(p.certificate.singular.begin(), p.certificate.singular.end()));
                   },
                   [](P& p, const AttributeValue& v) {
                     const auto& d = std::get<std::vector<double>>(v);
                     p.certificate.singular.assign(d.begin(), d.end());
                   },
                   polished},
      cert(&C::singular_values, "singular_values", "of dr/d(s, tau)"),
  };
  return schema;
}

}  // namespace

namespace {

// A trajectory is read whole: chunks of many rows, not the per-task rows' one (a
// chunk per node meant a deflate stream per node — 8000 of them, most of the
// results file's writing time, measured with perf on the robot's sweep).
// Only the control is compressed. The states, costates and switching functions are
// floating-point noise to deflate: the robot's shrank by 4, 26 and 4 %, and deflating
// them was 1.3 ms of each trajectory's 1.5 ms of writing. The seal's CRC guards them.
constexpr hsize_t kTrajectoryChunk = 4096;

void write_trajectory(H5::H5File& file, const std::string& group, const OptimalTrajectory& t, const ModelInfo& info) {
  const int n = info.num_states(), m = info.num_controls();
  H5::Group o = file.createGroup(group);
  const auto nodes = static_cast<hsize_t>(t.t.size());
  const auto Ni = static_cast<hsize_t>(t.intervals);
  h5::write(o, "t", t.t, {nodes});
  h5::write(o, "x", t.x, {nodes, static_cast<hsize_t>(n)});
  h5::write(o, "psi", t.psi, {nodes, static_cast<hsize_t>(n)});
  h5::write(o, "t_interval_start", t.t_interval_start, {Ni});
  h5::write(o, "u", t.u, {Ni, static_cast<hsize_t>(m)}, true, kTrajectoryChunk);
  h5::write(o, "switching_function", t.switching_function, {Ni, static_cast<hsize_t>(m)});
  H5::Group st = o.createGroup("switching_times");
  for (int k = 0; k < m; ++k)
    h5::write(st, info.controls[k].name, t.switching_times[k], {static_cast<hsize_t>(t.switching_times[k].size())});
  write_attributes(o, trajectory_schema(), TrajectoryAttributes{t.tau, t.bang_fraction, t.sign_agreement});
}

void write_polished(H5::H5File& file, const PolishResult& p, const ModelInfo& info) {
  const int m = info.num_controls();
  H5::Group g = file.createGroup("/sweep/polished");
  const PolishCertificate& c = p.certificate;
  write_attributes(g, polished_schema(), p);
  if (!p.polished) return;
  H5::Group st = g.createGroup("switching_times");
  for (int k = 0; k < m; ++k) {
    const std::vector<double> t = p.control.times_of(k);
    h5::write(st, info.controls[k].name, t, {static_cast<hsize_t>(t.size())});
  }
  const auto K = static_cast<hsize_t>(p.control.num_switches());
  h5::write(g, "switch_times", p.control.switch_times, {K});
  h5::write(g, "switch_control", p.control.switch_control, {K});
  h5::write(g, "arc_controls", p.control.arc_values, {K + 1, static_cast<hsize_t>(m)});
  h5::write(g, "t", c.t, {static_cast<hsize_t>(c.t.size())});
  h5::write(g, "switching_function", c.sigma, {static_cast<hsize_t>(c.t.size()), static_cast<hsize_t>(m)});
}

}  // namespace

void write_sweep_file(const std::string& path, const TimeSweepConfig& config, const SpecCopy& spec,
                      const SweepOutcome& outcome, const OptimalTrajectory* optimal, const OptimalTrajectory* below,
                      const std::function<SweepFileEnd()>& end) {
  H5::Exception::dontPrint();
  const ModelInfo& info = config.problem.model->info();
  const int n = info.num_states(), m = info.num_controls();
  const int N = config.problem.grid.intervals;

  const auto schema = tau_result_schema({n, m, N});
  constexpr std::uintmax_t kTrajectories = 1 << 20;  // about: two trajectories and the polish
  H5::H5File file = create_results_file(path, raw_bytes(schema, outcome.tasks) + kTrajectories);
  H5::Group root = file.openGroup("/");
  write_attributes(root, sweep_problem_schema(), sweep_problem_attributes(config.problem), false);

  H5::Group g = file.createGroup("/sweep");
  write_table(g, schema, outcome.tasks);
  write_stop_reasons(file);

  SweepAttributes a;
  a.tau_star = outcome.tau_star;
  a.reached = outcome.reached;
  a.phi_min = outcome.phi_min;
  a.tau_at_phi_min = outcome.tau_at_phi_min;
  a.bracket_lo = outcome.bracket_lo;
  a.bracket_hi = outcome.bracket_hi;
  a.optimal_task = outcome.optimal_task;
  a.message = outcome.message;
  a.settings = sweep_settings(config);

  if (optimal != nullptr) write_trajectory(file, "/sweep/optimal", *optimal, info);
  if (below != nullptr) write_trajectory(file, "/sweep/optimal_below", *below, info);
  const SweepFileEnd last = end();
  // Written once the polish is known: the answer is its τ* where it is certified.
  const bool certified = last.polished != nullptr && last.polished->polished && last.polished->certificate.certified;
  a.answer = !outcome.reached ? "not reached" : certified ? "polished and certified" : "the grid's";
  a.answer_tau_star = !outcome.reached ? SweepAttributes::kNaN : certified ? last.polished->tau : outcome.tau_star;
  write_attributes(g, sweep_attributes_schema(), a);
  write_provenance(root, "sweep", info, spec.text, spec.path, last.run, attribute_entries(sweep_problem_schema()));
  if (last.polished != nullptr) {
    write_polished(file, *last.polished, info);
    write_enumeration(file, "polish_outcome", polish_outcome_names(),
                      "how the polish of tau* ended, by code: the value of /sweep/polished's attribute outcome");
  }
  // Flushed, then closed for real with the groups still open (create_results_file
  // closes strongly): a full disk throws here, before the file is renamed into place.
  file.flush(H5F_SCOPE_GLOBAL);
  file.close();
}

namespace {

TrajectorySummary read_trajectory(const H5::Group& o, const std::vector<std::string>& control_names) {
  TrajectoryAttributes a;
  read_attributes(o, trajectory_schema(), a);
  TrajectorySummary t;
  t.tau = a.tau;
  t.bang_fraction = a.bang_fraction;
  t.sign_agreement = a.sign_agreement;
  t.bang_fraction.resize(control_names.size(), 0.0);
  t.sign_agreement.resize(control_names.size(), std::numeric_limits<double>::quiet_NaN());
  const H5::Group st = o.openGroup("switching_times");
  for (const std::string& c : control_names)
    t.switching_times.push_back(st.nameExists(c) ? h5::read_doubles(st, c) : std::vector<double>{});
  return t;
}

}  // namespace

SweepFile read_sweep_file(const H5::H5File& f) {
  SweepFile s;
  s.provenance = read_provenance(f, "sweep", "/sweep", "a sweep's", "`attain sweep SPEC -o FILE`");
  const H5::Group root = f.openGroup("/");
  read_attributes(root, sweep_problem_schema(), s.problem);
  const H5::Group g = f.openGroup("/sweep");
  read_attributes(g, sweep_attributes_schema(), s.sweep);
  // The rows by the schema the file was written with (sizes from its attributes).
  const SweepDims dims{static_cast<int>(s.provenance.state_names.size()),
                       static_cast<int>(s.problem.control_names.size()), s.sweep.settings.full_intervals};
  s.tasks = read_table(g, tau_result_schema(dims));
  if (g.nameExists("optimal")) s.optimal = read_trajectory(g.openGroup("optimal"), s.problem.control_names);
  if (g.nameExists("polished")) {
    const H5::Group p = g.openGroup("polished");
    PolishResult polished;
    read_attributes(p, polished_schema(), polished);
    polished.control.num_controls = static_cast<int>(s.problem.control_names.size());
    if (polished.polished && p.nameExists("switch_times")) {
      polished.control.switch_times = h5::read_doubles(p, "switch_times");
      polished.control.switch_control = h5::read_ints(p, "switch_control");
      polished.control.arc_values = h5::read_doubles(p, "arc_controls");
    }
    s.polished = std::move(polished);
  }
  return s;
}

SweepFile read_sweep_file(const std::string& path, bool ignore_checksum) {
  return read_results(path, ignore_checksum, [](const H5::H5File& f) { return read_sweep_file(f); });
}

}  // namespace attain::store
