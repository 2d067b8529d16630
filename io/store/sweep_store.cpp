#include "io/store/sweep_store.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <ctime>

#include "attain_version.hpp"
#include "io/store/h5.hpp"
#include "io/store/seal.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

std::string utc_now_iso8601() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_provenance(H5::Group& root, const std::string& kind, const ModelInfo& info,
                      const std::string& spec_text, const std::string& spec_path, const RunInfo& run) {
  h5::attribute(root, "attain_version", std::string(ATTAIN_VERSION));
  h5::attribute(root, "kind", kind);
  h5::attribute(root, "model", info.name);
  h5::attribute(root, "spec", spec_text);
  h5::attribute(root, "spec_path", spec_path);
  h5::attribute(root, "command", run.command);
  h5::attribute(root, "created_utc", run.created_utc);
  h5::attribute(root, "threads", static_cast<long long>(run.threads));
  h5::attribute(root, "wall_seconds", run.wall_seconds);
  h5::attribute(root, "host_cores", static_cast<long long>(sysconf(_SC_NPROCESSORS_ONLN)));
  h5::attribute(root, "time_unit", info.time_unit);
  if (run.ranks > 1) {
    h5::attribute(root, "mpi_ranks", static_cast<long long>(run.ranks));
    h5::attribute(root, "mpi_threads", std::vector<double>(run.rank_threads.begin(), run.rank_threads.end()));
    h5::attribute(root, "mpi_hosts", run.rank_hosts);
    H5::Group m = root.createGroup("mpi");
    h5::write(m, "task_rank", run.task_rank, {static_cast<hsize_t>(run.task_rank.size())});
  }
  std::vector<std::string> names, units;
  for (const auto& s : info.states) names.push_back(s.name), units.push_back(s.unit);
  h5::attribute(root, "state_names", names);
  h5::attribute(root, "state_units", units);
}

void write_sweep_problem(H5::Group& root, const spec::SweepSpec& spec) {
  const TerminalProblemData& d = spec.config.problem;
  std::vector<std::string> names, units;
  for (const auto& c : d.model->info().controls) names.push_back(c.name), units.push_back(c.unit);
  h5::attribute(root, "control_names", names);
  h5::attribute(root, "control_units", units);
  h5::attribute(root, "control_lower", d.lower);
  h5::attribute(root, "control_upper", d.upper);
  h5::attribute(root, "x0", d.x0);
  h5::attribute(root, "target", d.target);
  h5::attribute(root, "weights", d.weights);
}

void write_sweep_settings(H5::Group& g, const TimeSweepConfig& c, const std::string& points_name) {
  h5::attribute(g, "tau_min", c.tau_min);
  h5::attribute(g, "tau_max", c.tau_max);
  h5::attribute(g, points_name, static_cast<long long>(c.points));
  h5::attribute(g, "phi_tolerance", c.phi_tolerance);
  h5::attribute(g, "refine_to", c.refine_to);
  h5::attribute(g, "strategy", std::string(to_string(c.strategy)));
  h5::attribute(g, "method", std::string(to_string(c.solve.method)));
  h5::attribute(g, "trace", trace_setting(c.solve.optimizer.record_trace).second);
  h5::attribute(g, "full_intervals", static_cast<long long>(c.problem.grid.intervals));
}

namespace {

// A trajectory is read whole: chunks of many rows, not the per-task rows' one (a
// chunk per node meant a deflate stream per node — 8000 of them, most of the
// results file's writing time, measured with perf on the robot's sweep).
// Only the control is compressed. The states, costates and switching functions are
// floating-point noise to deflate: the robot's shrank by 4, 26 and 4 %, and deflating
// them was 1.3 ms of each trajectory's 1.5 ms of writing. The seal's CRC guards them.
constexpr hsize_t kTrajectoryChunk = 4096;

void write_trajectory(H5::H5File& file, const std::string& group, const OptimalTrajectory& t,
                      const ModelInfo& info) {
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
    h5::write(st, info.controls[k].name, t.switching_times[k],
              {static_cast<hsize_t>(t.switching_times[k].size())});
  h5::attribute(o, "tau", t.tau);
  h5::attribute(o, "bang_fraction", t.bang_fraction);
  h5::attribute(o, "sign_agreement", t.sign_agreement);
}

void write_polished(H5::H5File& file, const PolishResult& p, const ModelInfo& info) {
  const int m = info.num_controls();
  H5::Group g = file.createGroup("/sweep/polished");
  const PolishCertificate& c = p.certificate;
  h5::attribute(g, "status", p.status);
  h5::attribute(g, "polished", static_cast<long long>(p.polished ? 1 : 0));
  h5::attribute(g, "tau_star", p.tau);
  h5::attribute(g, "grid_tau_star", p.grid_tau);
  h5::attribute(g, "from_task", static_cast<long long>(p.from_task));
  h5::attribute(g, "iterations", static_cast<long long>(p.iterations));
  h5::attribute(g, "residual", p.residual);
  h5::attribute(g, "seconds", p.seconds);
  if (!p.polished) return;
  h5::attribute(g, "certified", static_cast<long long>(c.certified ? 1 : 0));
  h5::attribute(g, "verdict", c.verdict);
  h5::attribute(g, "independent_integrator", c.integrator);
  h5::attribute(g, "independent_distance", c.independent_distance);
  h5::attribute(g, "integrator_difference", c.integrator_difference);
  h5::attribute(g, "condition", c.condition);
  h5::attribute(g, "rank", static_cast<long long>(c.rank));
  h5::attribute(g, "unknowns", static_cast<long long>(c.unknowns));
  h5::attribute(g, "isolated", static_cast<long long>(c.isolated ? 1 : 0));
  h5::attribute(g, "reduced_hessian_min", c.reduced_hessian_min);
  h5::attribute(g, "multiplier_residual", c.multiplier_residual);
  h5::attribute(g, "abnormal", static_cast<long long>(c.abnormal ? 1 : 0));
  h5::attribute(g, "hamiltonian_deviation", c.hamiltonian_deviation);
  h5::attribute(g, "shorter_tau", c.shorter_tau);
  h5::attribute(g, "shorter_tau_distance", c.shorter_tau_distance);
  h5::attribute(g, "sign_agreement", c.sign_agreement);
  h5::attribute(g, "worst_sign_violation", c.worst_sign_violation);
  h5::attribute(g, "switching_function_at_switches", c.switching_function_at_switches);
  h5::attribute(g, "singular_control", std::vector<double>(c.singular.begin(), c.singular.end()));
  h5::attribute(g, "singular_values", c.singular_values);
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

void write_sweep_file(const std::string& path, const spec::SweepSpec& spec, const SweepOutcome& outcome,
                      const OptimalTrajectory* optimal, const OptimalTrajectory* below,
                      const std::function<SweepFileEnd()>& end) {
  H5::Exception::dontPrint();
  const ModelInfo& info = spec.config.problem.model->info();
  const int n = info.num_states(), m = info.num_controls();
  const int N = spec.config.problem.grid.intervals;

  const auto schema = tau_result_schema({n, m, N});
  constexpr std::uintmax_t kTrajectories = 1 << 20;  // about: two trajectories and the polish
  H5::H5File file = create_results_file(path, raw_bytes(schema, outcome.tasks) + kTrajectories);
  H5::Group root = file.openGroup("/");
  write_sweep_problem(root, spec);

  H5::Group g = file.createGroup("/sweep");
  write_table(g, schema, outcome.tasks);

  const TimeSweepConfig& c = spec.config;
  h5::attribute(g, "tau_star", outcome.tau_star);
  h5::attribute(g, "reached", static_cast<long long>(outcome.reached ? 1 : 0));
  h5::attribute(g, "phi_min", outcome.phi_min);
  h5::attribute(g, "tau_at_phi_min", outcome.tau_at_phi_min);
  h5::attribute(g, "bracket_lo", outcome.bracket_lo);
  h5::attribute(g, "bracket_hi", outcome.bracket_hi);
  h5::attribute(g, "optimal_task", static_cast<long long>(outcome.optimal_task));
  h5::attribute(g, "message", outcome.message);
  write_sweep_settings(g, c, "points");

  if (optimal != nullptr) write_trajectory(file, "/sweep/optimal", *optimal, info);
  if (below != nullptr) write_trajectory(file, "/sweep/optimal_below", *below, info);
  const SweepFileEnd last = end();
  write_provenance(root, "sweep", info, spec.text, spec.path, last.run);
  if (last.polished != nullptr) write_polished(file, *last.polished, info);
  // Flushed, then closed for real with the groups still open (create_results_file
  // closes strongly): a full disk throws here, before the file is renamed into place.
  file.flush(H5F_SCOPE_GLOBAL);
  file.close();
}

}  // namespace attain::store
