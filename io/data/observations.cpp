#include "io/data/observations.hpp"

#include <H5Cpp.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/spec/toml_reader.hpp"
#include "io/store/seal.hpp"

namespace attain::data {

using spec::parse_number;

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(cell.begin());
    cells.push_back(cell);
  }
  // "1.0," ends in an empty (missing) cell, which getline does not return ("1.0,\r" and
  // "1.0, " do: their last cell is the "\r" or " ", trimmed to empty above).
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// A value of the data: a number, or missing (an empty cell, NaN or NA): NaN.
double parse_value(const std::string& cell, const std::string& what) {
  if (cell.empty() || cell == "nan" || cell == "NaN" || cell == "NA") return std::nan("");
  return parse_number(cell, what);
}

Observations read_observations_h5(const std::string& path, const std::string& dataset, int n, const char* columns) {
  H5::Exception::dontPrint();
  Observations o;
  store::check_global_heaps(path);  // a data file is anyone's: walked before HDF5 reads it
  try {
    H5::H5File f(path, H5F_ACC_RDONLY);
    H5::DataSet ds = f.openDataSet(dataset);
    hsize_t dims[2] = {0, 0};
    if (ds.getSpace().getSimpleExtentNdims() != 2)
      throw InputError("data: '" + dataset + "' in '" + path + "' is not a 2-D table");
    ds.getSpace().getSimpleExtentDims(dims);
    if (static_cast<int>(dims[1]) != n + 1)
      throw InputError("data: '" + dataset + "' has " + std::to_string(dims[1]) + " columns; expected t and " +
                       std::to_string(n) + " " + columns);
    std::vector<double> v(dims[0] * dims[1]);
    ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
    for (hsize_t k = 0; k < dims[0]; ++k) {
      o.t.push_back(v[k * dims[1]]);
      for (int i = 0; i < n; ++i) o.y.push_back(v[k * dims[1] + 1 + i]);
    }
  } catch (const H5::Exception& e) {
    throw InputError("data: cannot read dataset '" + dataset + "' from '" + path + "': " + e.getDetailMsg());
  }
  return o;
}

}  // namespace

Observations read_observations_csv(const std::string& path, const ModelInfo& info) {
  return read_observations_csv(path, info.states, "model '" + info.name + "'");
}

void write_observations_csv(const std::string& path, const Observations& o, const ModelInfo& info) {
  write_observations_csv(path, o, info.states);
}

Observations read_observations_csv(const std::string& path, const std::vector<NamedQuantity>& columns,
                                   const std::string& whose) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError("data: '" + path + "' is a folder, not a data file");
  std::ifstream in(path);
  if (!in) throw InputError("data: cannot read '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) throw InputError("data: '" + path + "' is empty");
  const auto header = split_csv(line);
  const int n = static_cast<int>(columns.size());
  std::string expected = "t";
  for (const auto& s : columns) expected += "," + s.name;
  bool ok = static_cast<int>(header.size()) == n + 1 && header[0] == "t";
  for (int i = 0; ok && i < n; ++i) ok = header[i + 1] == columns[i].name;
  if (!ok)
    throw InputError("data: the header of '" + path + "' is '" + line + "'; " + whose + " needs '" + expected + "'");
  Observations o;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    if (line.empty() || line == "\r") continue;
    const auto cells = split_csv(line);
    const std::string where = path + ":" + std::to_string(row);
    if (static_cast<int>(cells.size()) != n + 1)
      throw InputError(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                       std::to_string(n + 1));
    o.t.push_back(parse_number(cells[0], where + " t"));
    for (int i = 0; i < n; ++i) o.y.push_back(parse_value(cells[i + 1], where + " " + columns[i].name));
  }
  return o;
}

void write_observations_csv(const std::string& path, const Observations& o, const std::vector<NamedQuantity>& columns) {
  std::ofstream out(path);
  if (!out) throw InputError("cannot write the data to '" + path + "'");
  out << "t";
  for (const auto& s : columns) out << ',' << s.name;
  out << '\n';
  const int n = static_cast<int>(columns.size());
  for (std::size_t k = 0; k < o.t.size(); ++k) {
    out << format_number(o.t[k]);
    for (int i = 0; i < n; ++i) {
      const double v = o.y[k * n + i];
      out << ',' << (std::isnan(v) ? std::string() : format_number(v));  // missing: an empty cell
    }
    out << '\n';
  }
  if (!out) throw InputError("writing the data to '" + path + "' failed");
}

void load_data(spec::IdentifySpec& s) {
  if (!s.file) throw InternalError("load_data: a spec that was not read from a file (no SpecFile to locate errors)");
  IdentificationProblemData& d = s.config.problem;
  if (s.data.size() != d.experiments.size())
    throw InternalError("load_data: a data source per experiment was not read");
  for (std::size_t e = 0; e < d.experiments.size(); ++e) {
    Experiment& x = d.experiments[e];
    const spec::DataSource& source = s.data[e];
    if (!source.file.empty()) {
      const std::string whose =
          d.observation ? std::string("the spec's [observables]") : "model '" + d.model->name() + "'";
      Observations o = source.dataset.empty() ? read_observations_csv(source.file, d.observables(), whose)
                                              : read_observations_h5(source.file, source.dataset, d.num_observables(),
                                                                     d.observation ? "observables" : "states");
      x.data.t = std::move(o.t);
      x.data.y = std::move(o.y);
    } else {
      s.file->validate([&] {
        // The initial state's length before it is integrated, named as the spec names it.
        const bool study = d.experiments.size() > 1 || !x.name.empty();
        require_size(study ? "experiment[" + std::to_string(e) + "].x0" : "problem.x0", x.x0, d.model->num_states(),
                     "model '" + d.model->name() + "' states");
        require_finite(study ? "experiment[" + std::to_string(e) + "].x0" : "problem.x0", x.x0);
        x.data.y = synthesize_observations(d.model, d.observation.get(), d.cvodes, x, source.true_parameters,
                                           source.true_observation_parameters, x.data.t, source.noise, source.seed);
      });
    }
  }
  // Every range in one place: the problem's own constructor, located in the spec here.
  s.file->validate([&] { (void)IdentificationProblem(d); });
}

spec::IdentifySpec read_identify_study(const std::string& path, const ModelRegistry& registry) {
  spec::IdentifySpec s = spec::read_identify_spec(path, registry);
  load_data(s);
  return s;
}

spec::IdentifySpec read_identify_study_text(const std::string& path, std::string text, const ModelRegistry& registry) {
  spec::IdentifySpec s = spec::read_identify_spec_text(path, std::move(text), registry);
  load_data(s);
  return s;
}

}  // namespace attain::data
