// `attain policy`: recall the optimal policy for given values from a parameter
// sweep's policy table (thesis Remark 3.1: "each time the robot load changes one
// has to recall the corresponding policy"), and simulate it to say how close it
// gets to the target.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/run_options.hpp"
#include "io/cli/model_libraries.hpp"
#include "io/store/output_file.hpp"
#include "io/cli/parse_util.hpp"
#include "io/cli/policy_report.hpp"
#include "io/spec/sweep_spec.hpp"
#include "io/store/kinds/parameter_sweep.hpp"
#include "io/store/seal.hpp"

namespace attain::cli {

namespace {

struct PolicyOptions {
  std::string file;
  std::vector<std::string> at;  // NAME=VALUE
  bool nearest = false;
  bool extrapolate = false;
  bool as_json = false;
  std::string csv;
  std::vector<std::string> models;
  bool ignore_checksum = false;
  bool no_polish = false;
};

// One value per axis from NAME=VALUE pairs; an axis of a single value may be left out.
std::vector<double> query_values(const PolicyTable& table, const std::vector<std::string>& pairs) {
  const auto& axes = table.grid.axes;
  std::string names;
  for (const auto& a : axes) names += (names.empty() ? "" : ", ") + a.name;
  std::map<std::string, double> given;
  for (const std::string& p : pairs) {
    const auto eq = p.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--at", "'" + p + "' is not NAME=VALUE (the grid's axes: " + names + ")");
    const std::string name = p.substr(0, eq);
    bool known = false;
    for (const auto& a : axes) known = known || a.name == name;
    if (!known) throw InputError("--at", "'" + name + "' is not an axis of this grid (its axes: " + names + ")");
    if (given.count(name) != 0) throw InputError("--at " + name, "is given twice");
    given[name] = parse_number(p.substr(eq + 1), "--at " + name);
  }
  std::vector<double> v;
  for (const auto& a : axes) {
    const auto it = given.find(a.name);
    if (it != given.end())
      v.push_back(it->second);
    else if (a.values.size() == 1)
      v.push_back(a.values.front());
    else
      throw InputError("--at", "no value for the axis '" + a.name + "' (give every axis: " + names + ")");
  }
  return v;
}

// φ of the recalled control on the problem at the values asked for; nullopt (with
// the reason) when the spec's model cannot be rebuilt here.
struct Simulated {
  double phi = std::nan("");
  std::vector<double> final_state;
  std::string not_simulated;
};

// The sweep's problem at the values asked for, from the stored spec (read once, for the
// polish and the simulation), or why it cannot be made here (a library that is not loaded).
struct ProblemAt {
  std::optional<TimeSweepConfig> config;
  std::string why;
};

ProblemAt problem_at(const store::PolicyFile& pf, const std::vector<double>& at,
                     const std::vector<std::string>& models) {
  ProblemAt p;
  try {
    const spec::SweepSpec spec = spec::read_sweep_spec_text(pf.spec_path, pf.spec_text, command_registry(models));
    p.config = pf.table.grid.config_with(spec.config, at);
  } catch (const InputError& e) {
    p.why = e.what();
  }
  return p;
}

Simulated simulate(const ProblemAt& here, const RecalledPolicy& r) {
  Simulated s;
  if (!here.config) {
    s.not_simulated = here.why;
    return s;
  }
  try {
    TimeSweepConfig c = *here.config;
    c.problem.grid.tau = r.tau;
    c.problem.grid.intervals = r.intervals;
    const TerminalProblem problem(c.problem);
    Rk4Workspace ws;
    s.phi = std::sqrt(2.0 * problem.cost(r.u.data(), ws));
    const int n = problem.num_states();
    const std::size_t last = ws.nodes.size() - static_cast<std::size_t>(n);
    s.final_state.assign(ws.nodes.begin() + static_cast<std::ptrdiff_t>(last), ws.nodes.end());
  } catch (const InputError& e) {
    s.not_simulated = e.what();
  }
  return s;
}

void write_csv(const std::string& path, const PolicyTable& table, const RecalledPolicy& r) {
  std::ostringstream out;
  for (std::size_t c = 0; c < table.control_names.size(); ++c) out << (c ? "," : "") << table.control_names[c];
  out << '\n' << std::setprecision(17);
  const std::size_t m = table.control_names.size();
  for (int j = 0; j < r.intervals; ++j) {
    for (std::size_t c = 0; c < m; ++c) out << (c ? "," : "") << r.u[static_cast<std::size_t>(j) * m + c];
    out << '\n';
  }
  store::write_text_output(path, out.str(), "--csv");
}

std::string values_text(const PolicyTable& t, const std::vector<double>& v) {
  std::string s;
  for (std::size_t a = 0; a < v.size(); ++a) s += (a ? ", " : "") + t.grid.axes[a].name + " = " + format_number(v[a]);
  return s;
}

void run_policy(const PolicyOptions& o) {
  if (!o.csv.empty()) {
    std::vector<std::string> inputs = command_model_libraries(o.models);
    inputs.push_back(o.file);
    store::refuse_output_over_inputs(o.csv, inputs, "--csv");
  }
  store::verify_results_file(o.file, o.ignore_checksum);
  const store::PolicyFile pf = store::read_policy_file(o.file);
  const PolicyTable& table = pf.table;
  const std::vector<double> at = query_values(table, o.at);
  RecalledPolicy r = recall_policy(table, at, {o.nearest, o.extrapolate});
  // The table's switching times are interpolated to second order in the grid's step: the
  // polish at the asked values makes the recall exact (a grid point's polished policy is
  // already).
  // --nearest asks for the stored policy as it is.
  const ProblemAt here = problem_at(pf, r.at, o.models);
  if (!o.no_polish && !o.nearest && r.reached && !(r.method == RecallMethod::kGridPoint && r.polished)) {
    if (!here.config) {
      r.polish = "not tried: " + here.why;
    } else {
      try {
        TimeSweepConfig c = *here.config;
        c.problem.grid.intervals = r.intervals;
        r = polish_recall(r, c.problem);  // a copy: r stands as it is if the polish throws
      } catch (const InputError& e) {
        r.polish = std::string("not tried: ") + e.what();
      } catch (const std::exception& e) {  // the recall stands; its polish failed (CVODES, …)
        r.polish = std::string("failed: ") + e.what();
      }
    }
  }
  const Simulated sim = simulate(here, r);
  if (!o.csv.empty()) write_csv(o.csv, table, r);
  const bool within = std::isfinite(sim.phi) && sim.phi <= table.phi_tolerance;

  if (o.as_json) {
    nlohmann::ordered_json j;
    j["model"] = pf.model;
    j["at"] = at;
    j["method"] = to_string(r.method);
    nlohmann::ordered_json used = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < r.points.size(); ++k)
      used.push_back({{"point", r.points[k]},
                      {"values", table.entries[static_cast<std::size_t>(r.points[k])].values},
                      {"weight", r.weights[k]}});
    j["grid_points"] = used;
    j["reached"] = r.reached;
    j["polished"] = r.polished;
    j["polished_here"] = r.polished_here;
    j["polish"] = r.polish;
    j["tau"] = r.tau;
    nlohmann::ordered_json controls = nlohmann::ordered_json::object();
    for (std::size_t c = 0; c < r.controls.size(); ++c)
      controls[table.control_names[c]] = {{"arcs", r.controls[c].arcs}, {"switches", r.controls[c].switches}};
    j["controls"] = controls;
    j["intervals"] = r.intervals;
    j["note"] = r.note;
    if (r.polished_here) {
      nlohmann::ordered_json recalled = nlohmann::ordered_json::object();
      for (std::size_t c = 0; c < r.recalled_controls.size(); ++c)
        recalled[table.control_names[c]] = {{"arcs", r.recalled_controls[c].arcs},
                                            {"switches", r.recalled_controls[c].switches}};
      j["recalled"] = {{"tau", r.recalled_tau}, {"controls", recalled}};
    }
    if (sim.not_simulated.empty())
      j["simulated"] = {{"phi", sim.phi},
                        {"within_tolerance", within},
                        {"phi_tolerance", table.phi_tolerance},
                        {"final_state", sim.final_state}};
    else
      j["simulated"] = {{"error", sim.not_simulated}};
    if (!o.csv.empty()) j["csv"] = o.csv;
    std::cout << j.dump(2) << '\n';
    return;
  }
  std::cout << pf.model << " at " << values_text(table, at) << ": ";
  switch (r.method) {
    case RecallMethod::kGridPoint:
      std::cout << "the policy of that grid point\n";
      break;
    case RecallMethod::kNearest:
      std::cout << "the policy of the nearest grid point, "
                << values_text(table, table.entries[static_cast<std::size_t>(r.points[0])].values) << '\n';
      break;
    case RecallMethod::kInterpolated:
    case RecallMethod::kExtrapolated: {
      std::cout << to_string(r.method) << " between " << r.points.size() << " grid points with the same switching "
                << "structure (" << structure_words(table, table.entries[static_cast<std::size_t>(r.points[0])].policy)
                << "):\n";
      for (std::size_t k = 0; k < r.points.size(); ++k)
        std::cout << "    " << values_text(table, table.entries[static_cast<std::size_t>(r.points[k])].values)
                  << "  weight " << std::setprecision(6) << r.weights[k] << '\n';
      break;
    }
  }
  if (!r.note.empty()) std::cout << "  " << r.note << '\n';
  const char* whose = r.points.size() > 1 ? "the grid points'" : "the grid point's";
  if (r.polished_here)
    std::cout << "  polished at " << values_text(table, at) << " and certified, from " << whose
              << (r.polished ? " polished" : " grid")
              << " tau* and switching times (recalled: tau* = " << format_number(r.recalled_tau) << ")\n";
  else if (!r.polish.empty())
    std::cout << "  not polished at " << values_text(table, at) << ": " << r.polish << '\n';
  std::cout << "  " << (r.reached ? "tau* = " : "tau0 = ") << format_number(r.tau)
            << (!r.reached        ? " (the grid point does not reach the target: its nearest approach)"
                : r.polished_here ? ""
                : r.polished      ? std::string(" (") + whose + " polished and certified tau* and switching times)"
                                  : std::string(" (") + whose + " grid solutions: not every one is polished)")
            << '\n';
  for (std::size_t c = 0; c < r.controls.size(); ++c) {
    std::cout << "  " << table.control_names[c] << ": " << r.controls[c].arcs;
    if (!r.controls[c].switches.empty()) std::cout << ", switching at";
    for (double t : r.controls[c].switches) std::cout << ' ' << format_number(t);
    std::cout << '\n';
  }
  if (!sim.not_simulated.empty()) {
    std::cout << "  not simulated: " << sim.not_simulated << '\n';
  } else {
    std::cout << "  simulated at " << values_text(table, at) << " on N = " << r.intervals
              << " intervals: " << (within ? "reaches the target, phi = " : "misses the target by phi = ")
              << format_number(sim.phi) << " (the sweep's tolerance: " << format_number(table.phi_tolerance) << ")\n";
  }
  if (!o.csv.empty())
    std::cout << "  control: " << o.csv << " (" << r.intervals << " rows on [0, " << format_number(r.tau)
              << "]; `attain simulate --controls` reads it)\n";
}

}  // namespace

void add_policy_command(CLI::App& app) {
  auto o = std::make_shared<PolicyOptions>();
  auto* cmd =
      app.add_subcommand("policy",
                         "Recall the time-optimal policy for given parameter values from a parameter sweep's results: "
                         "the nearest grid point, or tau* and the switching times interpolated between neighbours with "
                         "the same switching structure, then polished by switching times at the asked values and "
                         "certified; simulated to report how close it gets.");
  cmd->add_option("file", o->file, "Results file of `attain sweep` on a spec with [parameter_sweep]")->required();
  cmd->add_option("--at", o->at, "AXIS=VALUE, one per swept axis (repeatable), e.g. --at m_l=5.2")->required();
  cmd->add_flag("--nearest", o->nearest, "Take the nearest grid point's policy as it is; never interpolate or polish");
  cmd->add_flag("--extrapolate", o->extrapolate, "Allow values outside the grid (extrapolated from its edge)");
  cmd->add_flag("--no-polish", o->no_polish,
                "Keep the recalled (interpolated) tau* and switching times: do not polish them at the asked values "
                "(polished and certified there by default)");
  cmd->add_flag("--json", o->as_json, "Print one JSON object instead of text");
  cmd->add_option("--csv", o->csv, "Write the recalled control (N rows, one column per control) to this CSV");
  add_ignore_checksum_option(cmd, o->ignore_checksum);
  cmd->footer(
      "Example:\n  attain sweep specs/cylindrical_robot_load.toml -o load.h5\n"
      "  attain policy load.h5 --at m_l=5.2 --csv policy.csv");
  add_models_option(cmd, o->models);
  cmd->callback([o] { run_policy(*o); });
}

}  // namespace attain::cli
