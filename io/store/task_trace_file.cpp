#include "io/store/task_trace_file.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/store/h5.hpp"
#include "io/store/row_schema.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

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

}  // namespace

TaskTraceTable read_task_trace(const H5::H5File& f, const std::string& kind, int id) {
  TaskTraceTable t;
  t.group = group_of(kind);
  t.id = id;
  if (!f.nameExists(t.group)) throw InputError("the results file has no group '" + t.group + "'");
  const H5::Group g = f.openGroup(t.group);
  const std::vector<ColumnEntry> columns = read_column_entries(g);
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
  const std::vector<long long> offsets = h5::read_llongs(g, offsets_name("trace"));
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

}  // namespace attain::store
