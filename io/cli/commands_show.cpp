// `attain show`: a results file in words (or as one JSON object), read, never recomputed.

#include <cmath>
#include <limits>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/sweep_answer.hpp"
#include "io/cli/run_options.hpp"
#include "io/cli/policy_report.hpp"
#include "io/cli/trace_report.hpp"
#include "io/cli/identify_report.hpp"
#include "io/store/kinds/identify.hpp"
#include "io/store/journal.hpp"
#include "io/store/kinds/parameter_sweep.hpp"
#include "io/store/kinds/profile.hpp"
#include "io/store/result_rows.hpp"

namespace attain::cli {

namespace {

using json = nlohmann::ordered_json;  // keys in the order written: parameters as in the spec

// The root attributes every results file carries.
json provenance(const store::Provenance& p) {
  json j;
  j["kind"] = p.kind;
  j["model"] = p.model;
  j["attain_version"] = p.attain_version;
  j["created_utc"] = p.created_utc;
  j["command"] = p.command;
  j["threads"] = p.threads;
  j["wall_seconds"] = p.wall_seconds;
  if (p.mpi_ranks > 1) {
    j["mpi_ranks"] = p.mpi_ranks;
    j["mpi_hosts"] = p.mpi_hosts;
  }
  return j;
}

json sweep_summary(const store::SweepFile& file) {
  json j = provenance(file.provenance);
  const store::SweepAttributes& s = file.sweep;
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  j["reached"] = s.reached;
  // The answer first: the polished τ* where certified, else the grid's (named so).
  // (From the file's answer attributes; a file older than them: from its polish.)
  const bool certified = file.polished && file.polished->polished && file.polished->certificate.certified;
  j["tau_star"] = num(!s.answer.empty() ? s.answer_tau_star : certified ? file.polished->tau : s.tau_star);
  j["tau_star_source"] = !s.answer.empty() ? s.answer : s.reached ? answer_source(certified) : "not reached";
  j["grid_tau_star"] = num(s.tau_star);
  j["bracket"] = {num(s.bracket_lo), num(s.bracket_hi)};
  j["phi_min"] = num(s.phi_min);
  j["tau_at_phi_min"] = num(s.tau_at_phi_min);
  j["phi_tolerance"] = s.settings.phi_tolerance;
  j["message"] = s.message;
  j["strategy"] = s.settings.strategy;
  j["method"] = s.settings.method;
  j["tasks"] = file.tasks.size();
  int failed = 0;
  for (const TauResult& r : file.tasks) failed += r.status.failed();
  j["failed_tasks"] = failed;
  json grid = json::array();
  for (const TauResult& r : file.tasks)
    if (r.round == 0) grid.push_back({{"tau", r.tau}, {"phi", num(r.phi)}});
  j["grid"] = grid;
  const std::vector<std::string>& names = file.problem.control_names;
  if (file.optimal) {
    const store::TrajectorySummary& o = *file.optimal;
    json opt;
    opt["tau"] = o.tau;
    for (std::size_t c = 0; c < names.size(); ++c) opt["switching_times"][names[c]] = o.switching_times[c];
    for (std::size_t c = 0; c < names.size(); ++c) {
      opt["bang_fraction"][names[c]] = o.bang_fraction[c];
      opt["sign_agreement"][names[c]] = num(o.sign_agreement[c]);
    }
    j["optimal"] = opt;
  }
  if (file.polished) {
    const PolishResult& p = *file.polished;
    const PolishCertificate& c = p.certificate;
    json pj;
    pj["status"] = p.status;
    pj["polished"] = p.polished;
    pj["grid_tau_star"] = num(p.grid_tau);
    if (p.polished) {
      pj["tau_star"] = num(p.tau);
      pj["iterations"] = p.iterations;
      pj["seconds"] = num(p.seconds);
      pj["certified"] = c.certified;
      pj["verdict"] = c.verdict;
      pj["independent_integrator"] = c.integrator;
      pj["independent_distance"] = num(c.independent_distance);
      pj["condition"] = num(c.condition);
      pj["multiplier_residual"] = num(c.multiplier_residual);
      pj["hamiltonian_deviation"] = num(c.hamiltonian_deviation);
      pj["reduced_hessian_min"] = num(c.reduced_hessian_min);
      pj["shorter_tau"] = num(c.shorter_tau);
      pj["shorter_tau_distance"] = num(c.shorter_tau_distance);
      pj["isolated"] = c.isolated;
      pj["abnormal"] = c.abnormal;
      pj["switching_times"] = json::object();
      for (std::size_t k = 0; k < names.size(); ++k)
        pj["switching_times"][names[k]] = p.control.times_of(static_cast<int>(k));
    }
    j["polished"] = pj;
  }
  return j;
}

void print_sweep(const json& j) {
  std::cout << "sweep of " << j["model"].get<std::string>() << " (" << j["strategy"].get<std::string>() << ", "
            << j["method"].get<std::string>() << "; attain " << j["attain_version"].get<std::string>() << ", "
            << j["created_utc"].get<std::string>() << ")\n";
  const bool certified = j.contains("polished") && j["polished"].value("certified", false);
  std::cout << "  "
            << answer_first(j["message"].get<std::string>(), certified,
                            certified ? j["polished"]["tau_star"].get<double>() : std::nan(""))
            << '\n';
  if (!j["reached"].get<bool>())
    std::cout << "  m0 = " << j["phi_min"] << " (least distance to the target), at tau0 = " << j["tau_at_phi_min"]
              << '\n';
  std::cout << "  " << j["tasks"] << " terminal problems (" << j["failed_tasks"] << " failed), " << std::setprecision(3)
            << j["wall_seconds"].get<double>() << " s on " << j["threads"] << " thread(s)"
            << (j.contains("mpi_ranks") ? ", across " + std::to_string(j["mpi_ranks"].get<long long>()) + " MPI ranks"
                                        : std::string())
            << "\n";
  std::cout << "  phi on the grid (tau: phi):\n";
  int k = 0;
  for (const auto& g : j["grid"]) {
    std::ostringstream cell;
    cell << std::setprecision(4) << g["tau"].get<double>() << ": ";
    if (g["phi"].is_null())
      cell << "failed";
    else
      cell << std::scientific << std::setprecision(2) << g["phi"].get<double>();
    std::cout << (k % 4 == 0 ? "    " : "") << std::left << std::setw(22) << cell.str() << (k % 4 == 3 ? "\n" : "");
    ++k;
  }
  if (k % 4 != 0) std::cout << '\n';
  if (j.contains("optimal")) {
    const json& o = j["optimal"];
    std::cout << "  at tau = " << std::setprecision(8) << o["tau"].get<double>() << ":\n";
    for (const auto& [name, times] : o["switching_times"].items()) {
      std::cout << "    " << name << " switches at";
      if (times.empty()) std::cout << " (none)";
      for (const auto& t : times) std::cout << ' ' << std::setprecision(4) << t.get<double>();
      std::cout << "; " << std::round(100 * o["bang_fraction"][name].get<double>()) << "% on a bound";
      if (!o["sign_agreement"][name].is_null())
        std::cout << "; sign check (eq. 3.2-3.3) " << std::round(1000 * o["sign_agreement"][name].get<double>()) / 10
                  << "%";
      std::cout << '\n';
    }
  }
  if (j.contains("polished")) {
    const json& p = j["polished"];
    if (!p["polished"].get<bool>()) {
      std::cout << "  polish: " << p["status"].get<std::string>() << '\n';
    } else {
      std::cout << "  polished by switching times: tau* = " << std::setprecision(10) << p["tau_star"].get<double>()
                << " (the grid's " << std::setprecision(7) << p["grid_tau_star"].get<double>() << ")\n";
      for (const auto& [name, times] : p["switching_times"].items()) {
        std::cout << "    " << name << " switches at";
        if (times.empty()) std::cout << " (none)";
        for (const auto& t : times) std::cout << ' ' << std::setprecision(10) << t.get<double>();
        std::cout << '\n';
      }
      std::cout << "  " << p["verdict"].get<std::string>() << '\n';
    }
  }
}

json identify_summary(const store::IdentifyFile& file) {
  const store::IdentifyAttributes& a = file.identify;
  json j = provenance(file.provenance);
  const auto& names = a.parameter_names;
  j["parameter_names"] = names;
  j["best_cost"] = a.best_cost;
  j["noise_model"] = a.noise_model;
  if (j["noise_model"] == "gaussian" || j["noise_model"] == "laplace")
    j["best_negative_log_likelihood"] = a.best_cost + a.cost_offset;
  j["starts_at_best"] = a.starts_at_best;
  j["optima"] = a.optima;
  j["rank"] = a.rank;
  j["summary"] = a.summary;
  j["method"] = a.method;
  j["data_source"] = a.data_source;
  if (!file.observables.empty()) {
    j["observables"] = json::array();
    for (std::size_t i = 0; i < file.observables.size(); ++i)
      j["observables"].push_back(
          {{"name", file.observables[i]}, {"formula", i < file.formulas.size() ? file.formulas[i] : std::string()}});
  }
  const std::vector<StartResult>& rows = file.starts;
  j["starts"] = rows.size();
  int failed = 0;
  for (const StartResult& r : rows) failed += r.status.failed();
  j["failed_starts"] = failed;
  const long long best = a.best_start;
  if (best >= static_cast<long long>(rows.size()))
    throw InputError("the results file is inconsistent: best_start = " + std::to_string(best) + " but it holds " +
                     std::to_string(rows.size()) + " starts");
  if (best >= 0 && rows[best].alpha.size() == names.size()) {
    json b;
    for (std::size_t k = 0; k < names.size(); ++k) b[names[k]] = rows[best].alpha[k];
    j["best_estimate"] = b;
  }
  j["singular_values"] = file.singular_values;
  if (!file.experiments.empty()) {
    json all = json::array();
    for (const auto& x : file.experiments)
      all.push_back(
          {{"name", x.name}, {"parameter_names", x.parameter_names}, {"rank", x.rank}, {"summary", x.summary}});
    j["experiments"] = all;
    if (file.design_rank >= 0) j["design_rank"] = file.design_rank;
  }
  if (file.has_refined) {
    const store::RefinedAttributes& r = file.refined;
    json rj;
    rj["solved"] = r.solved != 0;
    rj["status"] = r.status;
    if (r.solved != 0) {
      rj["rtol"] = r.rtol;
      rj["cost"] = r.cost;
      rj["cost_before"] = r.cost_before;
      rj["largest_relative_change"] = r.largest_relative_change;
      json e;
      for (std::size_t k = 0; k < names.size() && k < file.refined_estimates.size(); ++k)
        e[names[k]] = file.refined_estimates[k];
      rj["estimate"] = e;
    }
    j["refined"] = rj;
  }
  return j;
}

void print_identify(const json& j) {
  std::cout << "identification of " << j["model"].get<std::string>() << " (" << j["method"].get<std::string>()
            << "; attain " << j["attain_version"].get<std::string>() << ", " << j["created_utc"].get<std::string>()
            << ")\n";
  std::cout << "  " << j["starts"] << " starts (" << j["failed_starts"] << " failed); best cost " << j["best_cost"]
            << (j.contains("best_negative_log_likelihood")
                    ? " (negative log-likelihood " + j["best_negative_log_likelihood"].dump() + ", " +
                          (j["noise_model"] == "laplace" ? "Laplace" : "Gaussian") + " noise)"
                    : std::string())
            << ", reached by " << j["starts_at_best"] << " start(s); " << j["optima"] << " distinct optima\n";
  if (j.contains("best_estimate")) {
    std::cout << "  best estimate:";
    for (const auto& [k, v] : j["best_estimate"].items()) std::cout << ' ' << k << " = " << v;
    std::cout << '\n';
  }
  if (j.contains("refined")) {
    const json& rj = j["refined"];
    store::RefinedAttributes r;
    r.solved = rj["solved"].get<bool>() ? 1 : 0;
    r.status = rj["status"].get<std::string>();
    std::vector<std::string> names;
    std::vector<double> estimates;
    if (r.solved != 0) {
      r.rtol = rj["rtol"].get<double>();
      r.cost = rj["cost"].get<double>();
      r.cost_before = rj["cost_before"].get<double>();
      r.largest_relative_change = rj["largest_relative_change"].get<double>();
      for (const auto& name : j["parameter_names"]) {
        names.push_back(name.get<std::string>());
        estimates.push_back(rj["estimate"].value(names.back(), std::nan("")));
      }
    }
    std::cout << "  " << refined_estimate_line(r, estimates, names) << '\n';
  }
  std::istringstream lines(j["summary"].get<std::string>());
  std::string line;
  while (std::getline(lines, line)) std::cout << "  " << line << '\n';
  if (j.contains("experiments")) {
    std::vector<store::IdentifyFile::ExperimentIdentifiability> experiments;
    for (const json& x : j["experiments"])
      experiments.push_back({x["name"].get<std::string>(), x["parameter_names"].get<std::vector<std::string>>(),
                             x["rank"].get<int>(), x["summary"].get<std::string>()});
    std::cout << experiments_identifiability_report(experiments, j.value("design_rank", j["rank"].get<int>()));
  }
  if (j.contains("observables")) {
    std::vector<std::string> names, formulas;
    for (const json& y : j["observables"]) {
      names.push_back(y["name"].get<std::string>());
      formulas.push_back(y["formula"].get<std::string>());
    }
    std::cout << observables_line(names, formulas);
  }
  std::cout << "  data: " << j["data_source"].get<std::string>() << '\n';
}

// The journals an interrupted run leaves, by their `kind`: what each is a journal of,
// what its rows are, the command that continues it, and its kind's reader.
struct JournalKindText {
  const char* kind;
  const char* run;      // "sweep"
  const char* tasks;    // what a row is, in the plural
  const char* command;  // the attain command that continues it
  const char* source;   // what that command is given first, when the journal does not say
  json (*summarise)(const JournalKindText& kind, const std::string& path);
};

template <auto read_journal>
json journal_json(const JournalKindText& k, const std::string& path) {
  const auto c = read_journal(path);
  json j;
  j["kind"] = k.kind;
  j["journal_of"] = k.run;
  j["model"] = c.header.model;
  j["tasks_done"] = c.rows.size();
  j["tasks"] = k.tasks;
  j["damaged_rows"] = c.damaged_rows;
  json settings = json::object();
  for (const auto& [key, value] : c.header.settings) settings[key] = value;
  j["settings"] = settings;
  std::string output = path;
  if (output.size() > 8 && output.compare(output.size() - 8, 8, ".partial") == 0) output.resize(output.size() - 8);
  const std::string source = c.header.source.empty() ? k.source : c.header.source;
  j["resume_command"] = "attain " + std::string(k.command) + " " + source + " -o " + output + " --resume";
  return j;
}

constexpr JournalKindText kJournalKinds[] = {
    {"sweep_journal", "sweep", "terminal problems", "sweep", "SPEC", journal_json<store::read_sweep_journal>},
    {"parameter_sweep_journal", "parameter sweep", "terminal problems", "sweep", "SPEC",
     journal_json<store::read_parameter_sweep_journal>},
    {"identify_journal", "identification", "starts", "identify", "SPEC", journal_json<store::read_identify_journal>},
    {"profile_journal", "profile", "profile points", "profile", "IDENTIFICATION",
     journal_json<store::read_profile_journal>},
};

// A journal, read by the reader of its own kind.
json journal_summary(const std::string& path, const std::string& why_not_a_results_file) {
  const std::string kind = store::journal_kind(path);
  for (const JournalKindText& k : kJournalKinds)
    if (kind == k.kind) return k.summarise(k, path);
  throw InputError("'" + path + "' is not a complete attain results file (" + why_not_a_results_file + ")" +
                   (kind.empty() ? "" : "; it is a journal of kind '" + kind + "', which this attain does not know"));
}

void print_journal(const json& j) {
  std::cout << "interrupted " << j["journal_of"].get<std::string>() << " of " << j["model"].get<std::string>() << ": "
            << j["tasks_done"] << ' ' << j["tasks"].get<std::string>() << " finished";
  std::string settings;
  for (const auto& [key, value] : j["settings"].items())
    settings += (settings.empty() ? "" : ", ") + key + " " + value.get<std::string>();
  if (!settings.empty()) std::cout << " (" << settings << ")";
  std::cout << '\n';
  if (j["damaged_rows"].get<std::size_t>() > 0)
    std::cout << "  " << j["damaged_rows"] << " more row(s) cannot be read: a resume solves them again\n";
  std::cout << "  continue with: " << j["resume_command"].get<std::string>() << '\n';
}

struct ShowOptions {
  std::string path;
  bool as_json = false;
  // A task's id: print its trace instead of the summary (kNoTrace: not asked).
  static constexpr int kNoTrace = std::numeric_limits<int>::min();
  int trace = kNoTrace;
  int every = 1;
  bool ignore_checksum = false;
};

void run_show(const ShowOptions& opt) {
  const std::string& path = opt.path;
  const bool as_json = opt.as_json;
  json j;
  if (opt.every < 1) throw InputError("--every", std::to_string(opt.every) + " must be at least 1");
  if (opt.trace != ShowOptions::kNoTrace && opt.trace < 0)
    throw InputError("--trace", std::to_string(opt.trace) + " is not a task id (ids start at 0)");
  const store::ResultsFileProbe probe = store::probe_results_file(path, opt.ignore_checksum);
  const std::string& kind = probe.kind;
  if (kind.empty()) {
    // An SWMR journal left by an interrupted run opens only in SWMR-read mode.
    if (opt.trace >= 0)
      throw InputError("--trace", "reads a complete results file; '" + path +
                                      "' is not one (an interrupted run's journal? finish it with --resume)");
    j = journal_summary(path, probe.why_not);
  } else {
    if (opt.trace >= 0) {
      const TaskTraceTable t = store::read_task_trace(path, kind, opt.trace);
      if (as_json)
        std::cout << task_trace_json(t).dump(2) << '\n';
      else
        print_task_trace(std::cout, t, opt.every);
      return;
    }
    if (!probe.describes_columns)
      throw InputError("'" + path + "' was written by attain " + probe.attain_version +
                       ", before results files described their columns; this attain reads files from 0.2 on "
                       "(rerun the spec, or read it with h5py)");
    if (kind == "sweep") {
      j = sweep_summary(store::read_sweep_file(path, true));
    } else if (kind == "identify") {
      j = identify_summary(store::read_identify_file(path, true));
    } else if (kind == "profile") {
      const store::ProfileFile pf = store::read_profile_file(path, true);
      j = provenance(pf.provenance);
      j["level"] = pf.profile.level;
      j["threshold"] = pf.profile.threshold;
      j["noise_model"] = pf.profile.noise_model;
      const std::vector<std::string>& names = pf.interval_names;
      const std::vector<std::string>&lo_end = pf.lower_end, &hi_end = pf.upper_end;
      const std::vector<double>&lo = pf.lower, &hi = pf.upper, &hlo = pf.hessian_lower, &hhi = pf.hessian_upper;
      json intervals = json::array();
      for (std::size_t k = 0; k < names.size(); ++k)
        intervals.push_back({{"parameter", names[k]},
                             {"lower", lo_end[k] == "crossed" ? json(lo[k]) : json()},
                             {"upper", hi_end[k] == "crossed" ? json(hi[k]) : json()},
                             {"lower_end", lo_end[k]},
                             {"upper_end", hi_end[k]},
                             {"hessian_lower", std::isfinite(hlo[k]) ? json(hlo[k]) : json()},
                             {"hessian_upper", std::isfinite(hhi[k]) ? json(hhi[k]) : json()}});
      j["intervals"] = intervals;
      if (!as_json) {
        std::cout << "profiles of " << j["model"].get<std::string>() << ": "
                  << format_number(100 * j["level"].get<double>()) << "% intervals ("
                  << j["noise_model"].get<std::string>() << ", J rises by "
                  << format_number(j["threshold"].get<double>()) << ")\n";
        for (const json& i : intervals) {
          auto end = [&](const char* key, const char* which) {
            return i[which] == "crossed" ? format_number(i[key].get<double>())
                                         : "open (" + i[which].get<std::string>() + ")";
          };
          std::cout << "  " << std::left << std::setw(10) << i["parameter"].get<std::string>() << " ["
                    << end("lower", "lower_end") << ", " << end("upper", "upper_end") << "]";
          if (!i["hessian_lower"].is_null())
            std::cout << "   Hessian's: [" << format_number(i["hessian_lower"].get<double>()) << ", "
                      << format_number(i["hessian_upper"].get<double>()) << "]";
          std::cout << '\n';
        }
        return;
      }
    } else if (kind == "parameter_sweep") {
      const store::PolicyFile pf = store::read_policy_file(path);
      if (!as_json) {
        print_policy_table(std::cout, pf.model, pf.table, 100000);
        return;
      }
      j = provenance(pf.provenance);
      const json table = policy_table_json(pf.table);
      for (const auto& [k, v] : table.items()) j[k] = v;
    } else {
      throw InputError("'" + path + "' is not an attain results file (no 'kind' attribute)");
    }
  }
  if (as_json) {
    std::cout << j.dump(2) << '\n';
  } else if (j.contains("journal_of")) {
    print_journal(j);
  } else if (j["kind"] == "identify") {
    print_identify(j);
  } else {
    print_sweep(j);
  }
}

}  // namespace

void add_show_command(CLI::App& app) {
  auto o = std::make_shared<ShowOptions>();
  auto* cmd = app.add_subcommand("show",
                                 "Summarise a results file: for a sweep tau* (or m0 and tau0), phi "
                                 "on the grid, the switching times; for an identification the best "
                                 "cost, the optima, the rank and the identifiable combinations; for a "
                                 "parameter sweep the policy table.");
  cmd->add_option("file", o->path, "Results file (HDF5) written by attain")->required();
  cmd->add_flag("--json", o->as_json, "Print one JSON object instead of text");
  cmd->add_option("--trace", o->trace,
                  "Print the per-iteration trace of the task with this id (a sweep's task_id, an "
                  "identification's start_id, a profile's point_id)");
  cmd->add_option("--every", o->every, "With --trace: every K-th iteration (and each solve's first and last)");
  add_ignore_checksum_option(cmd, o->ignore_checksum);
  cmd->footer(
      "Example:\n  attain show robot.h5\n  attain show robot.h5 --json | jq .tau_star\n"
      "  attain show robot.h5 --trace 12\n  attain show robot_id.h5 --trace 0 --every 10");
  cmd->callback([o] { run_show(*o); });
}

}  // namespace attain::cli
