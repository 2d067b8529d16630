// PEtab's YAML (yaml-cpp) and TSV tables read into a PetabProblem, and checked against
// each other and against the SBML model.
#include "io/petab/petab_problem.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/errors.hpp"

namespace attain::petab {

namespace {

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

// A file's text, refused above kMaxTableBytes before it is read.
std::string read_text(const std::string& path, const std::string& what) {
  std::error_code error;
  const auto size = std::filesystem::file_size(path, error);
  if (error) throw InputError(path + ": " + what + " cannot be read (" + error.message() + ")");
  if (size > static_cast<std::uintmax_t>(kMaxTableBytes))
    throw InputError(path + ": " + what + " has " + std::to_string(size) + " bytes: at most " +
                     std::to_string(kMaxTableBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": " + what + " cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct Table {
  std::string path;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;

  [[nodiscard]] int column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  }
  [[nodiscard]] CellLocation at(std::size_t row, int column) const {
    return {path, lines[row], column >= 0 ? header[static_cast<std::size_t>(column)] : std::string()};
  }
  [[nodiscard]] CellLocation at_header(const std::string& column) const { return {path, 1, column}; }
  // The cell, "" when the table has no such column.
  [[nodiscard]] std::string cell(std::size_t row, int column) const {
    return column < 0 ? std::string() : rows[row][static_cast<std::size_t>(column)];
  }
};

[[noreturn]] void fail(const CellLocation& at, const std::string& message) {
  throw InputError(at.text() + ": " + message);
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
  std::size_t start = 0;
  while (start < s.size() && s[start] == ' ') ++start;
  return s.substr(start);
}

Table read_table(const std::string& path, const std::string& what, const std::vector<std::string>& required) {
  std::string text = read_text(path, what);
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // a UTF-8 byte-order mark, as spreadsheets write
  Table table;
  table.path = path;
  std::size_t start = 0;
  int line = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line;
    std::string row_text = text.substr(start, end - start);
    start = end + 1;
    if (!row_text.empty() && row_text.back() == '\r') row_text.pop_back();
    if (trimmed(row_text).empty()) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<std::string> cells;
    std::size_t from = 0;
    while (true) {
      const std::size_t tab = row_text.find('\t', from);
      const std::string cell =
          trimmed(row_text.substr(from, tab == std::string::npos ? std::string::npos : tab - from));
      if (cell.size() > kMaxCellBytes)
        fail({path, line, table.header.size() > cells.size() ? table.header[cells.size()] : std::string()},
             "a cell of " + std::to_string(cell.size()) + " bytes: at most " + std::to_string(kMaxCellBytes));
      cells.push_back(cell);
      if (tab == std::string::npos) break;
      from = tab + 1;
    }
    if (table.header.empty()) {
      table.header = cells;
      std::set<std::string> seen;
      for (const std::string& name : cells) {
        if (name.empty()) fail({path, line, ""}, "the header has an empty column name");
        if (!seen.insert(name).second) fail({path, line, name}, "the column " + in_quotes(name) + " appears twice");
      }
      continue;
    }
    if (cells.size() > table.header.size())
      fail({path, line, ""}, "the row has " + std::to_string(cells.size()) + " cells but the header " +
                                 std::to_string(table.header.size()) + " columns");
    cells.resize(table.header.size());  // PEtab's writers leave empty trailing cells out
    table.rows.push_back(std::move(cells));
    table.lines.push_back(line);
    if (end == text.size()) break;
  }
  if (table.header.empty()) throw InputError(path + ": " + what + " is empty (no header)");
  for (const std::string& name : required)
    if (table.column(name) < 0)
      throw InputError(path + ":1: " + what + " has no column " + in_quotes(name) + " (it has: " + [&] {
        std::string list;
        for (const std::string& h : table.header) list += (list.empty() ? "" : ", ") + h;
        return list;
      }() + ")");
  return table;
}

// A number as PEtab writes one: a decimal, inf, -inf or nan (any case). nullopt otherwise.
bool parse_number(const std::string& text, double& value) {
  if (text.empty()) return false;
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "nan") {
    value = NAN;
    return true;
  }
  if (lower == "inf" || lower == "+inf" || lower == "infinity") {
    value = INFINITY;
    return true;
  }
  if (lower == "-inf" || lower == "-infinity") {
    value = -INFINITY;
    return true;
  }
  char* end = nullptr;
  errno = 0;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && errno == 0 && std::isfinite(value);
}

double number(const Table& table, std::size_t row, int column, bool allow_nan = false) {
  const std::string text = table.cell(row, column);
  double value = 0.0;
  if (!parse_number(text, value)) fail(table.at(row, column), in_quotes(text) + " is not a number");
  if (std::isnan(value) && !allow_nan) fail(table.at(row, column), "NaN is not allowed here");
  return value;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c) || c == '_'; });
}

std::string identifier(const Table& table, std::size_t row, int column) {
  const std::string text = table.cell(row, column);
  if (!is_identifier(text))
    fail(table.at(row, column), in_quotes(text) + " is not a PEtab id (a letter or _, then letters, digits and _)");
  return text;
}

// The file names under a YAML key: one string or a list of them, relative to the YAML's folder.
std::vector<std::string> files(const YAML::Node& node, const std::string& key, const std::string& yaml,
                               const std::string& folder) {
  const YAML::Node value = node[key];
  std::vector<std::string> out;
  if (!value) return out;
  const auto add = [&](const YAML::Node& item) {
    if (!item.IsScalar()) throw InputError(yaml + ": " + key + ": expected a file name");
    const std::string name = item.as<std::string>();
    out.push_back(std::filesystem::path(name).is_absolute() ? name : (std::filesystem::path(folder) / name).string());
  };
  if (value.IsSequence())
    for (const YAML::Node& item : value) add(item);
  else
    add(value);
  return out;
}

// One file under `key`: PEtab allows lists, attain reads one table of each kind.
std::string one_file(const YAML::Node& node, const std::string& key, const std::string& yaml,
                     const std::string& folder) {
  const std::vector<std::string> list = files(node, key, yaml, folder);
  if (list.empty()) throw InputError(yaml + ": " + key + " is missing");
  if (list.size() > 1)
    throw InputError(yaml + ": " + key + " lists " + std::to_string(list.size()) +
                     " files: attain reads one of each table (merge them into one)");
  return list.front();
}

// Row r's id in `column`: a PEtab id that no row before it has (`what` names the row's kind).
std::string unique_id(const Table& table, std::size_t r, const char* column, const char* what,
                      std::set<std::string>& seen) {
  const int c = table.column(column);
  const std::string id = identifier(table, r, c);
  if (!seen.insert(id).second) fail(table.at(r, c), std::string(what) + " " + in_quotes(id) + " appears twice");
  return id;
}

Override parse_override(const std::string& text, const CellLocation& at) {
  Override o;
  if (parse_number(text, o.number)) {
    if (std::isnan(o.number)) fail(at, "an override may not be NaN");
    return o;
  }
  if (!is_identifier(text)) fail(at, in_quotes(text) + " is neither a number nor a parameter's id");
  o.parameter = text;
  return o;
}

std::vector<Override> parse_overrides(const std::string& cell, const CellLocation& at) {
  std::vector<Override> out;
  if (cell.empty()) return out;
  std::size_t from = 0;
  while (true) {
    const std::size_t semicolon = cell.find(';', from);
    out.push_back(parse_override(
        trimmed(cell.substr(from, semicolon == std::string::npos ? std::string::npos : semicolon - from)), at));
    if (semicolon == std::string::npos) break;
    from = semicolon + 1;
  }
  return out;
}

}  // namespace

// How many placeholders `prefix`N_`observable` a formula has: the largest N (PEtab numbers them from 1).
int placeholder_count(const std::string& formula, const std::string& prefix, const std::string& observable,
                      const CellLocation& at) {
  int count = 0;
  std::size_t from = 0;
  while ((from = formula.find(prefix, from)) != std::string::npos) {
    const bool starts_a_name =
        from == 0 || !(std::isalnum(static_cast<unsigned char>(formula[from - 1])) || formula[from - 1] == '_');
    std::size_t end = from + prefix.size();
    while (end < formula.size() && std::isdigit(static_cast<unsigned char>(formula[end]))) ++end;
    const std::string suffix = "_" + observable;
    const bool is_placeholder = starts_a_name && end > from + prefix.size() &&
                                formula.compare(end, suffix.size(), suffix) == 0 &&
                                (end + suffix.size() == formula.size() ||
                                 !(std::isalnum(static_cast<unsigned char>(formula[end + suffix.size()])) ||
                                   formula[end + suffix.size()] == '_'));
    if (is_placeholder) {
      const int n = std::stoi(formula.substr(from + prefix.size(), end - from - prefix.size()));
      if (n < 1) fail(at, "placeholder " + prefix + "0_" + observable + ": PEtab numbers them from 1");
      count = std::max(count, n);
    }
    from = end;
  }
  return count;
}

std::string CellLocation::text() const {
  std::string s = path;
  if (line > 0) s += ":" + std::to_string(line);
  if (!column.empty()) s += ": column " + in_quotes(column);
  return s;
}

std::string observable_expression(const PetabObservable& observable, const std::string& formula, const char* column,
                                  const NameResolver& resolve) {
  try {
    return formula_to_expression(formula, resolve);
  } catch (const InputError& e) {
    throw InputError(CellLocation{observable.at.path, observable.at.line, column}.text() + ": observable " +
                     in_quotes(observable.id) + ": " + e.what());
  }
}

const char* to_string(Scale scale) { return scale == Scale::kLinear ? "lin" : scale == Scale::kLog ? "log" : "log10"; }
const char* to_string(Transformation transformation) {
  return transformation == Transformation::kLinear ? "lin" : transformation == Transformation::kLog ? "log" : "log10";
}
const char* to_string(NoiseDistribution distribution) {
  return distribution == NoiseDistribution::kNormal ? "normal" : "laplace";
}

const PetabParameter* PetabProblem::parameter(const std::string& id) const {
  for (const PetabParameter& p : parameters)
    if (p.id == id) return &p;
  return nullptr;
}
const PetabCondition* PetabProblem::condition(const std::string& id) const {
  for (const PetabCondition& c : conditions)
    if (c.id == id) return &c;
  return nullptr;
}
int PetabProblem::observable_index(const std::string& id) const {
  for (std::size_t i = 0; i < observables.size(); ++i)
    if (observables[i].id == id) return static_cast<int>(i);
  return -1;
}

PetabProblem read_petab(const std::string& yaml_path) {
  PetabProblem problem;
  problem.path = yaml_path;
  problem.folder = std::filesystem::path(yaml_path).parent_path().string();
  if (problem.folder.empty()) problem.folder = ".";
  const std::string text = read_text(yaml_path, "the PEtab problem");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yaml_path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": " + e.msg);
  }
  if (!root.IsMap())
    throw InputError(yaml_path + ": a PEtab problem is a YAML mapping (format_version, problems, ...)");
  const YAML::Node version = root["format_version"];
  if (!version || !version.IsScalar()) throw InputError(yaml_path + ": format_version is missing");
  const std::string v = version.as<std::string>();
  if (v != "1" && v != "1.0.0" && v.rfind("1.", 0) != 0)
    throw InputError(yaml_path + ": format_version " + v + ": attain reads PEtab version 1");
  const std::string parameter_file = one_file(root, "parameter_file", yaml_path, problem.folder);
  const YAML::Node problems = root["problems"];
  if (!problems || !problems.IsSequence() || problems.size() == 0)
    throw InputError(yaml_path + ": problems: expected a list with one problem");
  if (problems.size() > 1)
    throw InputError(yaml_path + ": problems: lists " + std::to_string(problems.size()) +
                     " problems: attain reads one");
  const YAML::Node p = problems[0];
  if (!p.IsMap()) throw InputError(yaml_path + ": problems[0]: expected a mapping");
  for (const char* key : {"sbml_files", "condition_files", "measurement_files", "observable_files"})
    if (!p[key]) throw InputError(yaml_path + ": problems[0]: " + std::string(key) + " is missing");
  problem.sbml_path = one_file(p, "sbml_files", yaml_path, problem.folder);
  const std::string condition_file = one_file(p, "condition_files", yaml_path, problem.folder);
  const std::string measurement_file = one_file(p, "measurement_files", yaml_path, problem.folder);
  const std::string observable_file = one_file(p, "observable_files", yaml_path, problem.folder);
  problem.table_paths = {parameter_file, condition_file, observable_file, measurement_file};

  problem.sbml = read_sbml(problem.sbml_path);
  const SbmlModel& sbml = problem.sbml;

  // Parameters.
  {
    const Table t =
        read_table(parameter_file, "the parameter table",
                   {"parameterId", "parameterScale", "lowerBound", "upperBound", "nominalValue", "estimate"});
    std::set<std::string> seen;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      PetabParameter q;
      q.at = t.at(r, t.column("parameterId"));
      q.id = unique_id(t, r, "parameterId", "parameter", seen);
      if (const auto kind = sbml.kind.find(q.id); kind != sbml.kind.end() && kind->second != EntityKind::kParameter)
        fail(q.at, in_quotes(q.id) + " is a " +
                       (kind->second == EntityKind::kState ? std::string("state") : std::string("rule's target")) +
                       " of the model, not a parameter");
      const std::string scale = t.cell(r, t.column("parameterScale"));
      if (scale == "lin")
        q.scale = Scale::kLinear;
      else if (scale == "log")
        q.scale = Scale::kLog;
      else if (scale == "log10")
        q.scale = Scale::kLog10;
      else
        fail(t.at(r, t.column("parameterScale")), in_quotes(scale) + " is not a scale (lin, log, log10)");
      const std::string estimate = t.cell(r, t.column("estimate"));
      if (estimate != "0" && estimate != "1")
        fail(t.at(r, t.column("estimate")), in_quotes(estimate) + " is neither 0 nor 1");
      q.estimate = estimate == "1";
      q.nominal = number(t, r, t.column("nominalValue"), !q.estimate);
      if (q.estimate) {
        q.lower = number(t, r, t.column("lowerBound"));
        q.upper = number(t, r, t.column("upperBound"));
        if (!(q.lower <= q.upper))
          fail(t.at(r, t.column("upperBound")), "the upper bound " + t.cell(r, t.column("upperBound")) +
                                                    " is below the lower bound " + t.cell(r, t.column("lowerBound")));
        if (q.scale != Scale::kLinear && !(q.lower > 0))
          fail(t.at(r, t.column("lowerBound")), "a " + scale + "-scale parameter needs a positive lower bound, not " +
                                                    t.cell(r, t.column("lowerBound")));
      } else {
        if (std::isnan(q.nominal)) fail(t.at(r, t.column("nominalValue")), "a fixed parameter needs a nominal value");
      }
      problem.parameters.push_back(q);
    }
    // Priors are kept for what uses them (an estimation refuses them): a simulation does not.
    if (const int c = t.column("objectivePriorType"); c >= 0)
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        const std::string prior = t.cell(r, c);
        if (!prior.empty() && prior != "parameterScaleUniform" && prior != "uniform") {
          problem.parameters[r].prior = prior;
          problem.parameters[r].prior_at = t.at(r, c);
        }
      }
  }
  const auto require_parameter = [&](const std::string& id, const CellLocation& at) {
    if (problem.parameter(id) == nullptr) fail(at, in_quotes(id) + " is not in the parameter table " + parameter_file);
  };

  // Conditions.
  {
    const Table t = read_table(condition_file, "the condition table", {"conditionId"});
    std::set<std::string> seen;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      PetabCondition c;
      c.at = t.at(r, t.column("conditionId"));
      c.id = unique_id(t, r, "conditionId", "condition", seen);
      for (std::size_t k = 0; k < t.header.size(); ++k) {
        const std::string& column = t.header[k];
        if (column == "conditionId" || column == "conditionName") continue;
        const CellLocation at = t.at(r, static_cast<int>(k));
        const auto kind = sbml.kind.find(column);
        if (kind == sbml.kind.end())
          fail(t.at_header(column),
               in_quotes(column) + " is not a species, compartment or parameter of the model " + problem.sbml_path);
        if (kind->second == EntityKind::kAssignment)
          fail(t.at_header(column), in_quotes(column) + " is given by a rule of the model: a condition cannot set it");
        if (problem.parameter(column) != nullptr)
          fail(t.at_header(column), in_quotes(column) + " is in the parameter table too (PEtab: one or the other)");
        ConditionValue value;
        value.at = at;
        // Empty or NaN: the entity keeps the model's value (a state, the one it has when the
        // condition starts: the model's initial value, or the pre-equilibration's).
        const std::string cell = t.cell(r, static_cast<int>(k));
        if (cell.empty()) {
          value.number = NAN;
        } else if (!parse_number(cell, value.number)) {
          if (!is_identifier(cell)) fail(at, in_quotes(cell) + " is neither a number nor a parameter's id");
          require_parameter(cell, at);
          value.parameter = cell;
        }
        c.values[column] = value;
      }
      problem.conditions.push_back(c);
    }
  }

  // Observables.
  {
    const Table t =
        read_table(observable_file, "the observable table", {"observableId", "observableFormula", "noiseFormula"});
    std::set<std::string> seen;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      PetabObservable o;
      o.at = t.at(r, t.column("observableId"));
      o.id = unique_id(t, r, "observableId", "observable", seen);
      if (sbml.kind.count(o.id) > 0) fail(o.at, in_quotes(o.id) + " is an id of the model too");
      o.formula = t.cell(r, t.column("observableFormula"));
      o.noise_formula = t.cell(r, t.column("noiseFormula"));
      if (o.formula.empty()) fail(t.at(r, t.column("observableFormula")), "the formula is empty");
      if (o.noise_formula.empty()) fail(t.at(r, t.column("noiseFormula")), "the formula is empty");
      const std::string transformation = t.cell(r, t.column("observableTransformation"));
      if (transformation.empty() || transformation == "lin")
        o.transformation = Transformation::kLinear;
      else if (transformation == "log")
        o.transformation = Transformation::kLog;
      else if (transformation == "log10")
        o.transformation = Transformation::kLog10;
      else
        fail(t.at(r, t.column("observableTransformation")),
             in_quotes(transformation) + " is not a transformation (lin, log, log10)");
      const std::string distribution = t.cell(r, t.column("noiseDistribution"));
      if (distribution.empty() || distribution == "normal")
        o.distribution = NoiseDistribution::kNormal;
      else if (distribution == "laplace")
        o.distribution = NoiseDistribution::kLaplace;
      else
        fail(t.at(r, t.column("noiseDistribution")),
             in_quotes(distribution) + " is not a distribution (normal, laplace)");
      problem.observables.push_back(o);
    }
  }

  // Measurements.
  {
    const Table t = read_table(measurement_file, "the measurement table",
                               {"observableId", "simulationConditionId", "time", "measurement"});
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      PetabMeasurement m;
      m.at = t.at(r, -1);
      m.observable = t.cell(r, t.column("observableId"));
      const int o = problem.observable_index(m.observable);
      if (o < 0)
        fail(t.at(r, t.column("observableId")),
             "observable " + in_quotes(m.observable) + " is not in " + observable_file);
      m.simulation = t.cell(r, t.column("simulationConditionId"));
      if (problem.condition(m.simulation) == nullptr)
        fail(t.at(r, t.column("simulationConditionId")),
             "condition " + in_quotes(m.simulation) + " is not in " + condition_file);
      m.preequilibration = t.cell(r, t.column("preequilibrationConditionId"));
      if (!m.preequilibration.empty() && problem.condition(m.preequilibration) == nullptr)
        fail(t.at(r, t.column("preequilibrationConditionId")),
             "condition " + in_quotes(m.preequilibration) + " is not in " + condition_file);
      m.time = number(t, r, t.column("time"));
      if (!(m.time >= 0)) fail(t.at(r, t.column("time")), "a time must be at least 0 (or inf: the steady state)");
      m.measurement = number(t, r, t.column("measurement"));
      const PetabObservable& observable = problem.observables[static_cast<std::size_t>(o)];
      if (observable.transformation != Transformation::kLinear && !(m.measurement > 0))
        fail(t.at(r, t.column("measurement")), "observable " + in_quotes(observable.id) + " is compared on a " +
                                                   to_string(observable.transformation) +
                                                   " scale: its measurements must be positive");
      const int oc = t.column("observableParameters");
      const int nc = t.column("noiseParameters");
      m.observable_parameters = parse_overrides(t.cell(r, oc), t.at(r, oc));
      m.noise_parameters = parse_overrides(t.cell(r, nc), t.at(r, nc));
      const int wanted_observable =
          placeholder_count(observable.formula, "observableParameter", observable.id, observable.at);
      const int wanted_noise =
          placeholder_count(observable.noise_formula, "noiseParameter", observable.id, observable.at);
      const CellLocation observable_cell{t.path, t.lines[r], "observableParameters"};
      const CellLocation noise_cell{t.path, t.lines[r], "noiseParameters"};
      if (static_cast<int>(m.observable_parameters.size()) != wanted_observable)
        fail(observable_cell, std::to_string(m.observable_parameters.size()) + " observable parameters for " +
                                  in_quotes(observable.id) + ", whose formula has " +
                                  std::to_string(wanted_observable) + " placeholders");
      if (static_cast<int>(m.noise_parameters.size()) != wanted_noise)
        fail(noise_cell, std::to_string(m.noise_parameters.size()) + " noise parameters for " +
                             in_quotes(observable.id) + ", whose noise formula has " + std::to_string(wanted_noise) +
                             " placeholders");
      for (const Override& v : m.observable_parameters)
        if (!v.parameter.empty()) require_parameter(v.parameter, t.at(r, oc));
      for (const Override& v : m.noise_parameters)
        if (!v.parameter.empty()) require_parameter(v.parameter, t.at(r, nc));
      m.cells = t.rows[r];
      problem.measurements.push_back(m);
    }
    problem.measurement_header = t.header;
    if (problem.measurements.empty()) throw InputError(measurement_file + ": the measurement table has no row");
  }
  return problem;
}

std::map<std::string, double> parameter_values(const PetabProblem& problem, const std::string& file) {
  std::map<std::string, double> values;
  for (const PetabParameter& p : problem.parameters) values[p.id] = p.nominal;
  if (file.empty()) {
    for (const PetabParameter& p : problem.parameters)
      if (std::isnan(p.nominal))
        fail(p.at, "parameter " + in_quotes(p.id) + " has no nominal value (give its value with --parameters FILE)");
    return values;
  }
  const Table t = read_table(file, "the parameter values", {"parameterId"});
  int value_column = t.column("value");
  if (value_column < 0) value_column = t.column("nominalValue");
  if (value_column < 0) throw InputError(file + ":1: the parameter values need a column 'value' or 'nominalValue'");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const std::string id = t.cell(r, t.column("parameterId"));
    if (problem.parameter(id) == nullptr)
      fail(t.at(r, t.column("parameterId")), in_quotes(id) + " is not a parameter of " + problem.path);
    values[id] = number(t, r, value_column);
  }
  for (const PetabParameter& p : problem.parameters)
    if (std::isnan(values[p.id])) fail(p.at, "parameter " + in_quotes(p.id) + " has no value in " + file);
  return values;
}

}  // namespace attain::petab
