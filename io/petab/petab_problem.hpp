// A PEtab v1 problem (https://petab.readthedocs.io, format version 1): the YAML file,
// its tables of parameters, conditions, observables and measurements (TSV), and its
// SBML model (sbml_model.hpp), read and checked against each other. Every error names
// the file, the row (its line) and the column; nothing is compiled or simulated here.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "io/petab/sbml_model.hpp"

namespace attain::petab {

// A table's cell, as an error names it: "file:line: column 'name'".
struct CellLocation {
  std::string path;
  int line = 0;
  std::string column;
  [[nodiscard]] std::string text() const;
};

enum class Scale { kLinear, kLog, kLog10 };
enum class Transformation { kLinear, kLog, kLog10 };
enum class NoiseDistribution { kNormal, kLaplace };
const char* to_string(Scale scale);
const char* to_string(Transformation transformation);
const char* to_string(NoiseDistribution distribution);

struct PetabParameter {
  std::string id;
  Scale scale = Scale::kLinear;
  double lower = 0.0, upper = 0.0;  // on the linear scale, as PEtab writes them
  double nominal = 0.0;             // linear scale
  bool estimate = false;
  // objectivePriorType when it is not uniform (empty: none): a term of the objective that
  // only an estimation would add.
  std::string prior;
  CellLocation at, prior_at;
};

// A condition's value for one entity: a number, NaN (PEtab's "keep"), or a parameter's id.
struct ConditionValue {
  double number = 0.0;
  std::string parameter;  // empty: `number`
  CellLocation at;
};

struct PetabCondition {
  std::string id;
  std::map<std::string, ConditionValue> values;  // by the SBML id of the column
  CellLocation at;
};

struct PetabObservable {
  std::string id;
  std::string formula, noise_formula;
  Transformation transformation = Transformation::kLinear;
  NoiseDistribution distribution = NoiseDistribution::kNormal;
  CellLocation at;
};

// An override of an observable's or noise formula's placeholder: a number or a parameter's id.
struct Override {
  double number = 0.0;
  std::string parameter;
};

struct PetabMeasurement {
  std::string observable;
  std::string preequilibration;  // empty: none
  std::string simulation;
  double time = 0.0;  // +inf: at the steady state
  double measurement = 0.0;
  std::vector<Override> observable_parameters, noise_parameters;
  std::vector<std::string> cells;  // the row as written (for the simulation table)
  CellLocation at;
};

struct PetabProblem {
  std::string path;    // the YAML file
  std::string folder;  // where its tables are (relative to it)
  std::vector<std::string> table_paths;
  std::string sbml_path;
  SbmlModel sbml;
  std::vector<PetabParameter> parameters;
  std::vector<PetabCondition> conditions;
  std::vector<PetabObservable> observables;
  std::vector<PetabMeasurement> measurements;
  std::vector<std::string> measurement_header;

  [[nodiscard]] const PetabParameter* parameter(const std::string& id) const;
  [[nodiscard]] const PetabCondition* condition(const std::string& id) const;
  [[nodiscard]] int observable_index(const std::string& id) const;
};

// The largest table and cell read: a bigger file or formula is refused before it is parsed.
inline constexpr long long kMaxTableBytes = 512LL << 20;
inline constexpr std::size_t kMaxCellBytes = 64 << 10;

// How many placeholders `prefix`N_`observable` (PEtab's observableParameterN_obs and
// noiseParameterN_obs) a formula names: the largest N. InputError at `at` for N = 0.
int placeholder_count(const std::string& formula, const std::string& prefix, const std::string& observable,
                      const CellLocation& at);

// One of an observable's formulas (its `column`: observableFormula or noiseFormula) in the
// inline grammar, names resolved by `resolve`; InputError at the observable table's row and
// column otherwise.
std::string observable_expression(const PetabObservable& observable, const std::string& formula, const char* column,
                                  const NameResolver& resolve);

// Reads the YAML file, its tables and its model. InputError naming the file, row and
// column of the first problem found.
PetabProblem read_petab(const std::string& yaml_path);

// The parameters' values (linear scale, by id): the nominal ones, or those of `file`, a
// table with the columns parameterId and value (or nominalValue: a parameter table),
// every id a parameter of the problem; the ones it leaves out keep their nominal values.
std::map<std::string, double> parameter_values(const PetabProblem& problem, const std::string& file = "");

}  // namespace attain::petab
