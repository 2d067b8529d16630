#include "io/cli/trace_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/store/h5.hpp"
#include "io/store/row_schema.hpp"
#include "io/store/table_io.hpp"

namespace attain::cli {

namespace {

std::string group_of(const std::string& kind) {
  if (kind == "sweep") return "/sweep";
  if (kind == "identify") return "/identify";
  if (kind == "profile") return "/profile";
  if (kind == "parameter_sweep") return "/policy/tasks";
  throw InputError("--trace", "a '" + kind + "' file has no task rows with traces");
}

// The row's own numbers worth a line above its trace, those of them the group has.
constexpr const char* kRowColumns[] = {"point", "round", "tau",  "intervals",  "parameter",   "direction",  "value",
                                       "J",     "phi",   "cost", "iterations", "evaluations", "best_start", "status"};

std::string number_text(double v) { return std::isfinite(v) ? format_number(v) : (std::isnan(v) ? "nan" : "inf"); }

// The thesis's tables print costs as .903 × 10^1; e-notation reads the same (the cost with
// more digits, so that its last changes show).
std::string sci(double v, int digits = 4) {
  if (!std::isfinite(v)) return number_text(v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return buf;
}

}  // namespace

TaskTraceTable read_task_trace(const H5::H5File& f, const std::string& kind, int id) {
  TaskTraceTable t;
  t.group = group_of(kind);
  t.id = id;
  if (!f.nameExists(t.group)) throw InputError("the results file has no group '" + t.group + "'");
  const H5::Group g = f.openGroup(t.group);
  const std::vector<store::ColumnEntry> columns = store::read_column_entries(g);
  if (columns.empty()) throw InputError("'" + t.group + "' has no columns table: the file predates traces");
  t.id_column = columns.front().name;
  const std::vector<int> ids = h5::read_ints(g, t.id_column);
  const auto at = std::find(ids.begin(), ids.end(), id);
  if (at == ids.end()) {
    const auto [lo, hi] = std::minmax_element(ids.begin(), ids.end());
    throw InputError("--trace",
                     std::to_string(id) + " is not a " + t.id_column + " of this file" +
                         (ids.empty() ? "" : " (" + std::to_string(*lo) + " .. " + std::to_string(*hi) + ")"));
  }
  const auto row = static_cast<std::size_t>(at - ids.begin());

  for (const char* name : kRowColumns) {
    const auto c = std::find_if(columns.begin(), columns.end(), [&](const auto& e) { return e.name == name; });
    if (c == columns.end() || c->width != 1) continue;
    std::string text;
    if (c->type == "string") {
      const std::vector<std::string> v = h5::read_strings(g, name);
      if (row < v.size()) text = v[row];
    } else if (c->type == "int" || c->type == "double") {
      const std::vector<double> v = h5::read_doubles(g, name);
      if (row < v.size()) text = number_text(v[row]);
    }
    if (!text.empty()) t.row.emplace_back(name, text);
  }

  const bool has = std::any_of(columns.begin(), columns.end(), [](const auto& e) { return e.name == "trace"; });
  if (!has || !g.nameExists("trace"))
    throw InputError("'" + t.group + "' keeps no traces (written before attain had them)");
  t.traced = h5::read_string_attr(g, "trace") != "off";
  const H5::DataSet ds = g.openDataSet("trace");
  t.fields = h5::read_strings_attr(ds, "fields");
  const std::vector<std::string> names = h5::read_strings_attr(g, "parameter_names");
  for (std::string& field : t.fields)
    if (field.rfind("alpha_", 0) == 0) {
      const std::size_t j = std::stoul(field.substr(6));
      if (j >= 1 && j <= names.size()) field = names[j - 1];
    }
  const std::vector<long long> offsets = h5::read_llongs(g, store::offsets_name("trace"));
  const std::size_t w = t.fields.size();
  if (w == 0 || offsets.size() != ids.size() + 1 || offsets[row] > offsets[row + 1])
    throw InputError("the results file is inconsistent: '" + t.group + "/trace_offsets' does not match its rows");
  const std::vector<double> all = h5::read_doubles(g, "trace");
  if (static_cast<std::size_t>(offsets[row + 1]) * w > all.size())
    throw InputError("the results file is inconsistent: '" + t.group + "/trace' is shorter than its offsets");
  t.entries.assign(all.begin() + offsets[row] * static_cast<long long>(w),
                   all.begin() + offsets[row + 1] * static_cast<long long>(w));
  return t;
}

TaskTraceTable read_task_trace(const std::string& path, const std::string& kind, int id) {
  try {
    const H5::H5File f(path, H5F_ACC_RDONLY);
    return read_task_trace(f, kind, id);
  } catch (const H5::Exception&) {
    throw InputError("--trace", "reads a complete results file; '" + path +
                                    "' is not one (an interrupted run's journal? finish it with --resume)");
  }
}

void print_task_trace(std::ostream& os, const TaskTraceTable& t, int every) {
  os << t.id_column << ' ' << t.id << ":";
  for (const auto& [k, v] : t.row) os << ' ' << k << " = " << v << (k == "status" ? "" : ",");
  os << '\n';
  const std::size_t w = t.fields.size(), n = t.entries.size() / std::max<std::size_t>(w, 1);
  if (n == 0) {
    os << (t.traced ? "  no iterations recorded (the task failed before its first)\n"
                    : "  no trace: the run was made with --no-trace\n");
    return;
  }
  // Fixed fields by position (sweeps/campaign/task_trace.hpp); then the parameters.
  constexpr std::size_t kSolve = 0, kIteration = 1, kFixed = 7;
  auto header = [&] {
    const char* head[] = {"iter", "cost", "|proj grad|", "step", "evals", "thread s"};
    os << "  " << std::right << std::setw(5) << head[0] << std::setw(15) << head[1];
    for (int k = 2; k < 6; ++k) os << std::setw(k == 4 ? 7 : 12) << head[k];
    for (std::size_t j = kFixed; j < w; ++j) os << std::setw(12) << t.fields[j].substr(0, 11);
    os << '\n';
  };
  auto value = [&](std::size_t e, std::size_t k) { return t.entries[e * w + k]; };
  const bool several_solves = value(n - 1, kSolve) != value(0, kSolve);
  for (std::size_t e = 0; e < n; ++e) {
    const bool first = e == 0 || value(e, kSolve) != value(e - 1, kSolve);
    const bool last = e + 1 == n || value(e + 1, kSolve) != value(e, kSolve);
    if (first && several_solves) os << "  solve " << number_text(value(e, kSolve)) << '\n';
    if (first && (several_solves || e == 0)) header();
    const auto iteration = static_cast<long long>(value(e, kIteration));
    if (every > 1 && !first && !last && iteration % every != 0) continue;
    os << "  " << std::setw(5) << iteration << std::setw(15) << sci(value(e, 2), 7) << std::setw(12) << sci(value(e, 3))
       << std::setw(12) << sci(value(e, 4)) << std::setw(7) << static_cast<long long>(value(e, 5)) << std::setw(12)
       << std::fixed << std::setprecision(6) << value(e, 6) << std::defaultfloat;
    for (std::size_t j = kFixed; j < w; ++j) os << std::setw(12) << std::setprecision(6) << value(e, j);
    os << std::setprecision(6) << '\n';
  }
}

nlohmann::ordered_json task_trace_json(const TaskTraceTable& t) {
  nlohmann::ordered_json j;
  j[t.id_column] = t.id;
  for (const auto& [k, v] : t.row) j[k] = v;
  j["traced"] = t.traced;
  j["fields"] = t.fields;
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  const std::size_t w = t.fields.size();
  for (std::size_t e = 0; w > 0 && e < t.entries.size() / w; ++e) {
    nlohmann::ordered_json entry = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < w; ++k) {
      const double v = t.entries[e * w + k];
      entry.push_back(std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr));
    }
    entries.push_back(std::move(entry));
  }
  j["entries"] = std::move(entries);
  return j;
}

}  // namespace attain::cli
