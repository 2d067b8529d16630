// `attain export`: every table of a results file of any kind as CSV files or one
// JSON object, for spreadsheets, pandas and scripts that do not read HDF5.
//
// A table is a group's datasets that share their first dimension: the task rows of a
// sweep, the starts of an identification, the points of a profile, the policy table,
// a trajectory (t, x, psi), the data and the fit. A 1-D dataset is a column, a 2-D one
// as many columns as it is wide (`x_1`, `x_2`, …); a 3-D one (a task's whole control,
// a start's Hessian) is left out and named on standard error. A group's per-iteration
// trace is a table of its own, each entry with the id of its task and the fields by
// name. pyPESTO's copy of the identification (/optimization, /problem, /profiling) and
// the layout tables (attributes, columns) are not exported: they repeat the rest.
#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "io/cli/commands.hpp"
#include "io/cli/run_options.hpp"
#include "io/store/h5.hpp"
#include "io/store/output_file.hpp"
#include "io/store/results_file.hpp"
#include "io/store/task_trace_file.hpp"

namespace attain::cli {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // the columns in the CSV's order

// One column of a table: doubles, or text (a string column), one value per row.
struct Column {
  std::string name;
  std::string source;  // where it comes from: "/sweep/final_state[:, 0]", "/sweep/trace[:, 2]"
  std::vector<double> numbers;
  std::vector<std::string> texts;
  bool is_text = false;
};

struct Table {
  std::string name;   // "sweep", "sweep_optimal", "identify_trace", …
  std::string group;  // "/sweep", "/sweep/optimal", …
  hsize_t rows = 0;
  std::vector<Column> columns;
};

// The datasets that name a group's rows (its first column, and a trace's task id).
bool is_row_id(const std::string& name) {
  return name == "task_id" || name == "start_id" || name == "point_id" || name == "point";
}

bool skipped_group(const std::string& path) {
  return path == "/optimization" || path == "/problem" || path == "/profiling";
}

std::string table_name(const std::string& group) {
  std::string s = group.substr(1);
  std::replace(s.begin(), s.end(), '/', '_');
  return s.empty() ? "root" : s;
}

// The columns of dataset `name` of g: one for a 1-D dataset, one per column of a 2-D one.
std::vector<Column> columns_of(const H5::Group& g, const std::string& name, const std::vector<hsize_t>& dims) {
  const H5::DataSet ds = g.openDataSet(name);
  const H5T_class_t type = ds.getTypeClass();
  std::vector<Column> out;
  const hsize_t rows = dims[0], width = dims.size() == 2 ? dims[1] : 1;
  if (type == H5T_STRING) {
    Column c;
    c.name = name;
    c.source = g.getObjName() + "/" + name;
    c.is_text = true;
    c.texts = h5::read_strings(g, name);
    out.push_back(std::move(c));
    return out;
  }
  std::vector<double> v(rows * width);
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  for (hsize_t j = 0; j < width; ++j) {
    Column c;
    c.name = width == 1 && dims.size() == 1 ? name : name + "_" + std::to_string(j + 1);
    c.source = g.getObjName() + "/" + name + (dims.size() == 1 ? "" : "[:, " + std::to_string(j) + "]");
    c.numbers.resize(rows);
    for (hsize_t r = 0; r < rows; ++r) c.numbers[r] = v[r * width + j];
    out.push_back(std::move(c));
  }
  return out;
}

// The trace of a group with `trace` (entries × fields) and `trace_offsets` (rows + 1):
// one row per entry, with the id of its task and the fields named as `show --trace` does.
Table trace_table(const H5::H5File& f, const std::string& kind, const H5::Group& g, const std::string& group) {
  Table t;
  t.name = table_name(group) + "_trace";
  t.group = group;
  const std::vector<long long> offsets = h5::read_llongs(g, "trace_offsets");
  const H5::DataSet ds = g.openDataSet("trace");
  hsize_t dims[2] = {0, 0};
  ds.getSpace().getSimpleExtentDims(dims);
  std::vector<double> v(dims[0] * dims[1]);
  if (!v.empty()) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  std::string id_column = "row";
  std::vector<std::string> fields;
  std::vector<int> ids;
  for (const char* c : {"task_id", "start_id", "point_id"})
    if (g.nameExists(c)) {
      id_column = c;
      ids = h5::read_ints(g, c);
      break;
    }
  if (!ids.empty()) {
    try {
      fields = store::read_task_trace(f, kind, ids.front()).fields;
    } catch (...) {  // an H5::Exception too: the names are a convenience, numbered columns instead
      fields.clear();
    }
  }
  if (fields.size() != dims[1]) {
    fields.clear();
    for (hsize_t j = 0; j < dims[1]; ++j) fields.push_back("field_" + std::to_string(j + 1));
  }
  Column id;
  id.name = id_column;
  id.source = group + "/" + id_column + " (by " + group + "/trace_offsets)";
  std::vector<Column> cols(dims[1]);
  for (hsize_t j = 0; j < dims[1]; ++j) {
    cols[j].name = fields[j];
    cols[j].source = group + "/trace[:, " + std::to_string(j) + "]";
  }
  for (std::size_t r = 0; r + 1 < offsets.size(); ++r)
    for (long long e = offsets[r]; e < offsets[r + 1] && e >= 0 && static_cast<hsize_t>(e) < dims[0]; ++e) {
      id.numbers.push_back(r < ids.size() ? ids[r] : static_cast<double>(r));
      for (hsize_t j = 0; j < dims[1]; ++j) cols[j].numbers.push_back(v[static_cast<hsize_t>(e) * dims[1] + j]);
    }
  t.rows = id.numbers.size();
  t.columns.push_back(std::move(id));
  for (Column& c : cols) t.columns.push_back(std::move(c));
  return t;
}

// Every table of the group at `path` and of the groups below it.
void collect(const H5::H5File& f, const std::string& kind, const std::string& path, std::vector<Table>& tables,
             std::vector<std::string>& left_out) {
  if (skipped_group(path)) return;
  const H5::Group g = f.openGroup(path);
  std::map<hsize_t, std::vector<std::string>> by_rows;  // first dimension -> dataset names, in file order
  std::map<std::string, std::vector<hsize_t>> shape;    // each kept dataset's dimensions
  std::vector<std::string> subgroups;
  const bool traced = g.nameExists("trace") && g.nameExists("trace_offsets");
  for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
    const std::string name = g.getObjnameByIdx(i);
    const H5G_obj_t type = g.getObjTypeByIdx(i);
    if (type == H5G_GROUP) {
      subgroups.push_back(path == "/" ? "/" + name : path + "/" + name);
      continue;
    }
    if (type != H5G_DATASET || name == "attributes" || name == "columns") continue;
    if (traced && (name == "trace" || name == "trace_offsets")) continue;
    const H5::DataSet ds = g.openDataSet(name);
    const H5::DataSpace space = ds.getSpace();
    const int rank = space.getSimpleExtentNdims();
    const H5T_class_t c = ds.getTypeClass();
    if (rank < 1 || rank > 2 || (c != H5T_INTEGER && c != H5T_FLOAT && c != H5T_STRING) ||
        (c == H5T_STRING && rank != 1)) {
      left_out.push_back(path + (path == "/" ? "" : "/") + name);
      continue;
    }
    std::vector<hsize_t>& dims = shape[name];
    dims.resize(static_cast<std::size_t>(rank));
    space.getSimpleExtentDims(dims.data());
    by_rows[dims[0]].push_back(name);
  }
  // The set with the time `t` or the rows' id takes the group's name (or the only set);
  // each other set adds the shortest of its datasets' names (optimal's `u`: the control).
  const auto is_main = [&](const std::vector<std::string>& names) {
    if (by_rows.size() == 1) return true;
    return std::any_of(names.begin(), names.end(), [](const std::string& n) { return n == "t" || is_row_id(n); });
  };
  for (auto& [rows, names] : by_rows) {
    // The rows' id first, the rest in the file's (alphabetical) order.
    std::stable_partition(names.begin(), names.end(), is_row_id);
    Table t;
    const std::string shortest = *std::min_element(
        names.begin(), names.end(), [](const std::string& a, const std::string& b) { return a.size() < b.size(); });
    t.name = table_name(path) + (is_main(names) ? "" : "_" + shortest);
    t.group = path;
    t.rows = rows;
    for (const std::string& name : names)
      for (Column& c : columns_of(g, name, shape[name])) t.columns.push_back(std::move(c));
    tables.push_back(std::move(t));
  }
  if (traced) tables.push_back(trace_table(f, kind, g, path));
  for (const std::string& s : subgroups) collect(f, kind, s, tables, left_out);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_text(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream o;
  o << std::setprecision(17) << v;
  return o.str();
}

std::string csv_of(const Table& t) {
  std::string out;
  for (std::size_t c = 0; c < t.columns.size(); ++c) out += (c ? "," : "") + csv_field(t.columns[c].name);
  out += '\n';
  for (hsize_t r = 0; r < t.rows; ++r) {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      const Column& col = t.columns[c];
      out += c ? "," : "";
      out += col.is_text ? csv_field(r < col.texts.size() ? col.texts[r] : "") : number_text(col.numbers[r]);
    }
    out += '\n';
  }
  return out;
}

json json_of(const Table& t) {
  json columns = json::object(), sources = json::object();
  for (const Column& c : t.columns) {
    sources[c.name] = c.source;
    if (c.is_text) {
      columns[c.name] = c.texts;
      continue;
    }
    json values = json::array();
    for (double v : c.numbers) values.push_back(std::isfinite(v) ? json(v) : json(nullptr));
    columns[c.name] = std::move(values);
  }
  return {{"group", t.group}, {"rows", t.rows}, {"columns", std::move(columns)}, {"sources", std::move(sources)}};
}

struct ExportOptions {
  std::string file, csv_dir;
  bool as_json = false, ignore_checksum = false;
};

void run_export(const ExportOptions& o) {
  if (o.as_json == !o.csv_dir.empty()) throw InputError("export: give one of --csv DIR or --json");
  const store::ResultsFileProbe probe = store::probe_results_file(o.file, o.ignore_checksum);
  if (probe.kind.empty())
    throw InputError(
        "'" + o.file + "' is not a complete results file" + (probe.why_not.empty() ? "" : " (" + probe.why_not + ")") +
        ": export reads what a finished run wrote (an interrupted run's journal: finish it with --resume)");
  std::vector<Table> tables;
  std::vector<std::string> left_out;
  store::read_results(o.file, o.ignore_checksum, [&](const H5::H5File& f) {
    collect(f, probe.kind, "/", tables, left_out);
    return 0;
  });
  // Names made from group paths can meet (/a_b and /a/b): the later ones are numbered.
  std::map<std::string, int> seen;
  for (Table& t : tables)
    if (const int n = seen[t.name]++; n > 0) t.name += "_" + std::to_string(n + 1);
  if (o.as_json) {
    json j = {{"kind", probe.kind}, {"file", o.file}, {"tables", json::object()}, {"left_out", left_out}};
    for (const Table& t : tables) j["tables"][t.name] = json_of(t);
    std::cout << j.dump(1) << '\n';
    return;
  }
  std::error_code ec;
  fs::create_directories(o.csv_dir, ec);
  if (!fs::is_directory(o.csv_dir)) throw InputError("--csv", "cannot create the folder '" + o.csv_dir + "'");
  std::string stem = fs::path(o.file).filename().string();
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, ".h5") == 0) stem.resize(stem.size() - 3);
  for (const Table& t : tables) {
    const std::string path = (fs::path(o.csv_dir) / (stem + "_" + t.name + ".csv")).string();
    store::refuse_output_over_inputs(path, {o.file}, "--csv");
    store::write_text_output(path, csv_of(t), "--csv");
    std::cout << path << '\n';
  }
  if (!left_out.empty()) {
    std::cerr << "attain: not exported (not a column: more than two dimensions, a scalar, or a 2-D or compound "
                 "type; read them from the HDF5 file):";
    for (const std::string& s : left_out) std::cerr << ' ' << s;
    std::cerr << '\n';
  }
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto o = std::make_shared<ExportOptions>();
  auto* cmd = app.add_subcommand(
      "export",
      "Write every table of a results file (any kind) as CSV files or one JSON object: the tasks with phi(tau), the "
      "starts and estimates, the profile points and intervals, the policy table, trajectories, data and fits, and "
      "each per-iteration trace with its task's id. A 2-D dataset is a column per entry (x_1, x_2, ...); 3-D ones are "
      "named on stderr and left in the HDF5 file.");
  cmd->add_option("file", o->file, "Results file (HDF5) written by attain")->required();
  cmd->add_option("--csv", o->csv_dir, "Folder for the CSV files, DIR/<file>_<table>.csv (created if missing)");
  cmd->add_flag("--json", o->as_json,
                "Print one JSON object {kind, tables: {name: {group, rows, columns, sources}}} instead");
  add_ignore_checksum_option(cmd, o->ignore_checksum);
  cmd->footer(
      "Example:\n  attain export robot.h5 --csv tables/     # tables/robot_sweep.csv, robot_sweep_optimal.csv, ...\n"
      "  attain export robot_id.h5 --json | jq '.tables.identify.columns.cost'");
  cmd->callback([o] { run_export(*o); });
}

}  // namespace attain::cli
