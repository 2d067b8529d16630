// `attain show`: a results file in words (or as one JSON object), read, never recomputed.
#include <H5Cpp.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/run_options.hpp"
#include "io/cli/policy_report.hpp"
#include "io/cli/trace_report.hpp"
#include "io/store/h5.hpp"
#include "io/store/journal.hpp"
#include "io/store/parameter_sweep_store.hpp"
#include "io/store/profile_store.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/seal.hpp"
#include "io/store/table_io.hpp"

namespace attain::cli {

namespace {

using json = nlohmann::ordered_json;  // keys in the order written: parameters as in the spec

using h5::read_double_attr;
using h5::read_int_attr;
using h5::read_string_attr;
using h5::read_strings_attr;

// The root attributes every results file carries (store::write_provenance writes them).
json provenance(const H5::Group& root, const std::string& kind) {
  json j;
  j["kind"] = kind;
  j["model"] = read_string_attr(root, "model");
  j["attain_version"] = read_string_attr(root, "attain_version");
  j["created_utc"] = read_string_attr(root, "created_utc");
  j["command"] = read_string_attr(root, "command");
  j["threads"] = read_int_attr(root, "threads");
  j["wall_seconds"] = read_double_attr(root, "wall_seconds");
  if (root.attrExists("mpi_ranks")) {
    j["mpi_ranks"] = read_int_attr(root, "mpi_ranks");
    j["mpi_hosts"] = read_strings_attr(root, "mpi_hosts");
  }
  return j;
}

json sweep_summary(const H5::H5File& f) {
  const H5::Group root = f.openGroup("/");
  json j = provenance(root, "sweep");
  const H5::Group s = f.openGroup("/sweep");
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  j["reached"] = read_int_attr(s, "reached") != 0;
  j["tau_star"] = num(read_double_attr(s, "tau_star"));
  j["bracket"] = {num(read_double_attr(s, "bracket_lo")), num(read_double_attr(s, "bracket_hi"))};
  j["phi_min"] = num(read_double_attr(s, "phi_min"));
  j["tau_at_phi_min"] = num(read_double_attr(s, "tau_at_phi_min"));
  j["phi_tolerance"] = read_double_attr(s, "phi_tolerance");
  j["message"] = read_string_attr(s, "message");
  j["strategy"] = read_string_attr(s, "strategy");
  j["method"] = read_string_attr(s, "method");
  // The rows by the schema the file was written with (sizes from its attributes).
  const store::SweepDims dims{static_cast<int>(read_strings_attr(root, "state_names").size()),
                              static_cast<int>(read_strings_attr(root, "control_names").size()),
                              static_cast<int>(read_int_attr(s, "full_intervals"))};
  const std::vector<TauResult> rows = store::read_table(s, store::tau_result_schema(dims));
  j["tasks"] = rows.size();
  int failed = 0;
  for (const TauResult& r : rows) failed += r.status.failed();
  j["failed_tasks"] = failed;
  json grid = json::array();
  for (const TauResult& r : rows)
    if (r.round == 0) grid.push_back({{"tau", r.tau}, {"phi", num(r.phi)}});
  j["grid"] = grid;
  if (s.nameExists("optimal")) {
    const H5::Group o = s.openGroup("optimal");
    json opt;
    opt["tau"] = read_double_attr(o, "tau");
    const auto names = read_strings_attr(root, "control_names");
    const H5::Group st = o.openGroup("switching_times");
    for (const auto& c : names)
      if (st.nameExists(c)) opt["switching_times"][c] = h5::read_doubles(st, c);
    std::vector<double> bang(names.size()), sign(names.size());
    if (o.attrExists("bang_fraction")) o.openAttribute("bang_fraction").read(H5::PredType::NATIVE_DOUBLE, bang.data());
    if (o.attrExists("sign_agreement")) o.openAttribute("sign_agreement").read(H5::PredType::NATIVE_DOUBLE, sign.data());
    for (std::size_t c = 0; c < names.size(); ++c) {
      opt["bang_fraction"][names[c]] = bang[c];
      opt["sign_agreement"][names[c]] = num(sign[c]);
    }
    j["optimal"] = opt;
  }
  if (s.nameExists("polished")) {  // absent in files from before the polish
    const H5::Group p = s.openGroup("polished");
    json pj;
    pj["status"] = read_string_attr(p, "status");
    pj["polished"] = read_int_attr(p, "polished") != 0;
    pj["grid_tau_star"] = num(read_double_attr(p, "grid_tau_star"));
    if (pj["polished"].get<bool>()) {
      pj["tau_star"] = num(read_double_attr(p, "tau_star"));
      pj["iterations"] = read_int_attr(p, "iterations");
      pj["seconds"] = num(read_double_attr(p, "seconds"));
      pj["certified"] = read_int_attr(p, "certified") != 0;
      pj["verdict"] = read_string_attr(p, "verdict");
      pj["independent_integrator"] = read_string_attr(p, "independent_integrator");
      for (const char* key : {"independent_distance", "condition", "multiplier_residual", "hamiltonian_deviation",
                              "reduced_hessian_min", "shorter_tau", "shorter_tau_distance"})
        pj[key] = num(read_double_attr(p, key));
      pj["isolated"] = read_int_attr(p, "isolated") != 0;
      pj["abnormal"] = read_int_attr(p, "abnormal") != 0;
      const auto names = read_strings_attr(root, "control_names");
      const H5::Group st = p.openGroup("switching_times");
      pj["switching_times"] = json::object();
      for (const auto& c : names)
        if (st.nameExists(c)) pj["switching_times"][c] = h5::read_doubles(st, c);
    }
    j["polished"] = pj;
  }
  return j;
}

void print_sweep(const json& j) {
  std::cout << "sweep of " << j["model"].get<std::string>() << " (" << j["strategy"].get<std::string>()
            << ", " << j["method"].get<std::string>() << "; attain " << j["attain_version"].get<std::string>()
            << ", " << j["created_utc"].get<std::string>() << ")\n";
  std::cout << "  " << j["message"].get<std::string>() << '\n';
  if (!j["reached"].get<bool>())
    std::cout << "  m0 = " << j["phi_min"] << " (least distance to the target), at tau0 = "
              << j["tau_at_phi_min"] << '\n';
  std::cout << "  " << j["tasks"] << " terminal problems (" << j["failed_tasks"] << " failed), "
            << std::setprecision(3) << j["wall_seconds"].get<double>() << " s on " << j["threads"]
            << " thread(s)" << (j.contains("mpi_ranks") ? ", across " + std::to_string(j["mpi_ranks"].get<long long>()) + " MPI ranks" : std::string())
            << "\n";
  std::cout << "  phi on the grid (tau: phi):\n";
  int k = 0;
  for (const auto& g : j["grid"]) {
    std::ostringstream cell;
    cell << std::setprecision(4) << g["tau"].get<double>() << ": ";
    if (g["phi"].is_null()) cell << "failed";
    else cell << std::scientific << std::setprecision(2) << g["phi"].get<double>();
    std::cout << (k % 4 == 0 ? "    " : "") << std::left << std::setw(22) << cell.str()
              << (k % 4 == 3 ? "\n" : "");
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
        std::cout << "; sign check (eq. 3.2-3.3) "
                  << std::round(1000 * o["sign_agreement"][name].get<double>()) / 10 << "%";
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

json identify_summary(const H5::H5File& f) {
  const H5::Group root = f.openGroup("/");
  json j = provenance(root, "identify");
  const H5::Group g = f.openGroup("/identify");
  const auto names = read_strings_attr(g, "parameter_names");
  j["parameter_names"] = names;
  j["best_cost"] = read_double_attr(g, "best_cost");
  j["noise_model"] = read_string_attr(g, "noise_model");
  if (j["noise_model"] == "gaussian")
    j["best_negative_log_likelihood"] = read_double_attr(g, "best_cost") + read_double_attr(g, "cost_offset");
  j["starts_at_best"] = read_int_attr(g, "starts_at_best");
  j["optima"] = read_int_attr(g, "optima");
  j["rank"] = read_int_attr(g, "rank");
  j["summary"] = read_string_attr(g, "summary");
  j["method"] = read_string_attr(g, "method");
  j["data_source"] = read_string_attr(g, "data_source");
  const std::vector<StartResult> rows =
      store::read_table(g, store::start_result_schema(static_cast<int>(names.size())));
  j["starts"] = rows.size();
  int failed = 0;
  for (const StartResult& r : rows) failed += r.status.failed();
  j["failed_starts"] = failed;
  const long long best = read_int_attr(g, "best_start");
  if (best >= static_cast<long long>(rows.size()))
    throw InputError("the results file is inconsistent: best_start = " + std::to_string(best) + " but it holds " +
                     std::to_string(rows.size()) + " starts");
  if (best >= 0 && rows[best].alpha.size() == names.size()) {
    json b;
    for (std::size_t k = 0; k < names.size(); ++k) b[names[k]] = rows[best].alpha[k];
    j["best_estimate"] = b;
  }
  j["singular_values"] = h5::read_doubles(g.openGroup("identifiability"), "singular_values");
  return j;
}

void print_identify(const json& j) {
  std::cout << "identification of " << j["model"].get<std::string>() << " (" << j["method"].get<std::string>()
            << "; attain " << j["attain_version"].get<std::string>() << ", " << j["created_utc"].get<std::string>()
            << ")\n";
  std::cout << "  " << j["starts"] << " starts (" << j["failed_starts"] << " failed); best cost " << j["best_cost"]
            << (j.contains("best_negative_log_likelihood")
                    ? " (negative log-likelihood " + j["best_negative_log_likelihood"].dump() + ", Gaussian noise)"
                    : std::string())
            << ", reached by " << j["starts_at_best"] << " start(s); " << j["optima"]
            << " distinct optima\n";
  if (j.contains("best_estimate")) {
    std::cout << "  best estimate:";
    for (const auto& [k, v] : j["best_estimate"].items()) std::cout << ' ' << k << " = " << v;
    std::cout << '\n';
  }
  std::istringstream lines(j["summary"].get<std::string>());
  std::string line;
  while (std::getline(lines, line)) std::cout << "  " << line << '\n';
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
  int trace = -1;  // a task's id: print its trace instead of the summary
  int every = 1;
  bool ignore_checksum = false;
};

void run_show(const ShowOptions& opt) {
  const std::string& path = opt.path;
  const bool as_json = opt.as_json;
  H5::Exception::dontPrint();
  json j;
  if (!std::filesystem::exists(path)) throw InputError("cannot read '" + path + "' (missing, unreadable or truncated)");
  store::verify_results_file(path, opt.ignore_checksum);  // before HDF5 parses a byte of it
  try {
    if (!H5::H5File::isHdf5(path)) throw InputError("'" + path + "' is not an HDF5 file");
  } catch (const H5::Exception&) {
    throw InputError("cannot read '" + path + "' (missing, unreadable or truncated)");
  }
  if (opt.every < 1) throw InputError("--every", std::to_string(opt.every) + " must be at least 1");
  if (opt.trace < -1) throw InputError("--trace", std::to_string(opt.trace) + " is not a task id (ids start at 0)");
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    const std::string kind = read_string_attr(f.openGroup("/"), "kind");
    if (opt.trace >= 0) {
      const TaskTraceTable t = read_task_trace(f, kind, opt.trace);
      if (as_json)
        std::cout << task_trace_json(t).dump(2) << '\n';
      else
        print_task_trace(std::cout, t, opt.every);
      return;
    }
    const std::string group = kind == "sweep" ? "/sweep" : "/identify";
    if ((kind == "sweep" || kind == "identify") && f.nameExists(group) &&
        store::read_column_entries(f.openGroup(group)).empty())
      throw InputError("'" + path + "' was written by attain " + read_string_attr(f.openGroup("/"), "attain_version") +
                       ", before results files described their columns; this attain reads files from 0.2 on "
                       "(rerun the spec, or read it with h5py)");
    if (kind == "sweep") {
      j = sweep_summary(f);
    } else if (kind == "identify") {
      j = identify_summary(f);
    } else if (kind == "profile") {
      j = provenance(f.openGroup("/"), kind);
      const H5::Group g = f.openGroup("/profile");
      j["level"] = read_double_attr(g, "level");
      j["threshold"] = read_double_attr(g, "threshold");
      j["noise_model"] = read_string_attr(g, "noise_model");
      const H5::Group iv = g.openGroup("intervals");
      const std::vector<std::string> names = h5::read_strings(iv, "name"), lo_end = h5::read_strings(iv, "lower_end"),
                                     hi_end = h5::read_strings(iv, "upper_end");
      const std::vector<double> lo = h5::read_doubles(iv, "lower"), hi = h5::read_doubles(iv, "upper"),
                                hlo = h5::read_doubles(iv, "hessian_lower"), hhi = h5::read_doubles(iv, "hessian_upper");
      if (lo.size() != names.size() || hi.size() != names.size() || lo_end.size() != names.size() ||
          hi_end.size() != names.size() || hlo.size() != names.size() || hhi.size() != names.size())
        throw InputError("the results file is inconsistent: /profile/intervals has columns of unequal length");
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
        std::cout << "profiles of " << j["model"].get<std::string>() << ": " << format_number(100 * j["level"].get<double>())
                  << "% intervals (" << j["noise_model"].get<std::string>() << ", J rises by "
                  << format_number(j["threshold"].get<double>()) << ")\n";
        for (const json& i : intervals) {
          auto end = [&](const char* key, const char* which) {
            return i[which] == "crossed" ? format_number(i[key].get<double>()) : "open (" + i[which].get<std::string>() + ")";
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
      j = provenance(f.openGroup("/"), kind);
      const json table = policy_table_json(pf.table);
      for (const auto& [k, v] : table.items()) j[k] = v;
    } else {
      throw InputError("'" + path + "' is not an attain results file (no 'kind' attribute)");
    }
  } catch (const H5::Exception& e) {
    // An SWMR journal left by an interrupted run opens only in SWMR-read mode.
    if (opt.trace >= 0)
      throw InputError("--trace", "reads a complete results file; '" + path +
                                      "' is not one (an interrupted run's journal? finish it with --resume)");
    j = journal_summary(path, e.getDetailMsg());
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
  auto* cmd = app.add_subcommand("show", "Summarise a results file: for a sweep tau* (or m0 and tau0), phi "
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
  cmd->footer("Example:\n  attain show robot.h5\n  attain show robot.h5 --json | jq .tau_star\n"
              "  attain show robot.h5 --trace 12\n  attain show robot_id.h5 --trace 0 --every 10");
  cmd->callback([o] { run_show(*o); });
}

}  // namespace attain::cli
