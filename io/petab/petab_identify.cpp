// A PEtab problem as an identification problem (see petab_identify.hpp).
#include "io/petab/petab_identify.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <tuple>

#include "engine/errors.hpp"
#include "engine/integrators/input_signal.hpp"
#include "models/inline/expression.hpp"
#include "models/inline/observables.hpp"

namespace attain::petab {

namespace {

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

bool uses_name(const std::string& expression, const std::string& name) {
  std::size_t from = 0;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  while ((from = expression.find(name, from)) != std::string::npos) {
    const std::size_t end = from + name.size();
    if ((from == 0 || !word(expression[from - 1])) && (end == expression.size() || !word(expression[end]))) return true;
    from = end;
  }
  return false;
}

// A parameter's value where the fit has none of its own: its nominal value, or (an estimated one
// without) the middle of its bounds.
double nominal_or_middle(const PetabParameter& p) {
  return std::isnan(p.nominal) ? 0.5 * (p.lower + p.upper) : p.nominal;
}

std::string override_text(const Override& o, const CellLocation& at) {
  return o.parameter.empty() ? number_expression(o.number, at.text()) : o.parameter;
}

// One observable of the identification: a PEtab observable under one row's overrides (and
// the replicate's copy).
struct Variant {
  int observable = 0;
  std::vector<std::string> observable_overrides, noise_overrides;  // as override_text
  int replicate = 0;
  bool operator<(const Variant& o) const {
    return std::tie(observable, observable_overrides, noise_overrides, replicate) <
           std::tie(o.observable, o.observable_overrides, o.noise_overrides, o.replicate);
  }
};

}  // namespace

std::string petab_text(const PetabProblem& problem) {
  std::string text;
  std::vector<std::string> files = {problem.path};
  files.insert(files.end(), problem.table_paths.begin(), problem.table_paths.end());
  files.push_back(problem.sbml_path);
  for (const std::string& file : files) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    text += "# file: " + file + "\n" + content.str();
    if (!text.empty() && text.back() != '\n') text += "\n";
  }
  return text;
}

PetabIdentification petab_identification(const PetabProblem& problem, const PetabModel& compiled) {
  const SbmlModel& sbml = problem.sbml;
  const ModelInfo& info = compiled.model->info();
  const int n = info.num_states();
  for (const PetabParameter& p : problem.parameters)
    if (p.estimate && !p.prior.empty())
      throw InputError(p.prior_at.text() + ": prior " + in_quotes(p.prior) + " of " + in_quotes(p.id) +
                       ": attain identify fits the likelihood alone (a prior is not supported)");
  for (const PetabMeasurement& m : problem.measurements) {
    if (!m.preequilibration.empty())
      throw InputError(m.at.text() + ": pre-equilibration (condition " + in_quotes(m.preequilibration) +
                       ") is not supported by attain identify yet (attain petab simulate supports it)");
    if (std::isinf(m.time))
      throw InputError(m.at.text() + ": a steady-state measurement (time inf) is not supported by attain identify yet");
  }
  NoiseKind kind = problem.observables.front().distribution == NoiseDistribution::kLaplace ? NoiseKind::kLaplace
                                                                                           : NoiseKind::kGaussian;
  for (const PetabObservable& o : problem.observables)
    if ((o.distribution == NoiseDistribution::kLaplace) != (kind == NoiseKind::kLaplace))
      throw InputError(o.at.text() + ": observable " + in_quotes(o.id) +
                       ": a study's noise is all normal or all Laplace (attain identify does not mix them)");

  // The formulas' own parameters q: the parameter table's ids that are not the model's.
  std::map<std::string, std::string> own_name;
  std::set<std::string> taken;
  for (const NamedQuantity& s : info.states) taken.insert(s.name);
  for (const Parameter& p : info.parameters) taken.insert(p.name);
  std::vector<Parameter> own;
  std::vector<double> own_values;
  std::vector<std::string> own_ids;
  for (const PetabParameter& p : problem.parameters) {
    if (sbml.kind.count(p.id) > 0) continue;
    std::string name = p.id;
    while (!is_inline_name(name) || taken.count(name) > 0) name += "_";
    taken.insert(name);
    own_name[p.id] = name;
    Parameter q;
    q.name = name;
    q.default_value = nominal_or_middle(p);
    own.push_back(q);
    own_values.push_back(q.default_value);
    own_ids.push_back(p.id);
  }

  // The experiments: one per simulation condition, in order of first appearance.
  std::vector<std::string> conditions;
  for (const PetabMeasurement& m : problem.measurements)
    if (std::find(conditions.begin(), conditions.end(), m.simulation) == conditions.end())
      conditions.push_back(m.simulation);

  // The variants, and where each measurement goes.
  std::map<Variant, int> variant_index;
  std::vector<Variant> variants;
  std::vector<int> row_variant(problem.measurements.size());
  {
    // (condition, time, observable, overrides) → how many rows so far: the replicate's copy.
    std::map<std::tuple<std::string, double, Variant>, int> seen;
    for (std::size_t r = 0; r < problem.measurements.size(); ++r) {
      const PetabMeasurement& m = problem.measurements[r];
      Variant v;
      v.observable = problem.observable_index(m.observable);
      for (const Override& o : m.observable_parameters) v.observable_overrides.push_back(override_text(o, m.at));
      for (const Override& o : m.noise_parameters) v.noise_overrides.push_back(override_text(o, m.at));
      v.replicate = seen[{m.simulation, m.time, v}]++;
      const auto [it, added] = variant_index.emplace(v, static_cast<int>(variants.size()));
      if (added) variants.push_back(v);
      row_variant[r] = it->second;
    }
  }

  const auto estimated = [&](const std::string& id) {
    const PetabParameter* p = problem.parameter(id);
    return p != nullptr && p->estimate;
  };
  const auto value_of = [&](const std::string& id) {
    const PetabParameter* p = problem.parameter(id);
    return nominal_or_middle(*p);
  };

  // Every name a formula may use: the model's states and parameters, the formulas' own.
  inline_model::Declarations declared;
  for (const NamedQuantity& q : info.states) declared.states.push_back(q.name);
  for (const Parameter& q : info.parameters) declared.parameters.push_back(q.name);
  for (const Parameter& q : own) declared.parameters.push_back(q.name);

  // The observables' formulas with each variant's placeholders put in, and their noise.
  std::vector<inline_model::ObservableDefinition> outputs;
  std::vector<double> sigma(variants.size(), 1.0);
  std::vector<std::string> sigma_parameter(variants.size());  // an estimated noise level's PEtab id
  std::map<int, int> copies;
  for (std::size_t k = 0; k < variants.size(); ++k) {
    const Variant& v = variants[k];
    const PetabObservable& observable = problem.observables[static_cast<std::size_t>(v.observable)];
    const NameResolver resolve = [&](const std::string& id) -> std::string {
      const auto placeholder = [&](const char* prefix, const std::vector<std::string>& values) -> std::string {
        const std::string head = std::string(prefix);
        const std::string tail = "_" + observable.id;
        if (id.rfind(head, 0) != 0 || id.size() <= head.size() + tail.size() ||
            id.compare(id.size() - tail.size(), tail.size(), tail) != 0)
          return {};
        const std::string digits = id.substr(head.size(), id.size() - head.size() - tail.size());
        if (digits.empty() || !std::all_of(digits.begin(), digits.end(),
                                           [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
          return {};
        const std::size_t slot = std::stoul(digits) - 1;
        if (slot >= values.size()) throw InputError("placeholder " + in_quotes(id) + " is not set by the measurement");
        const std::string& value = values[slot];
        if (own_name.count(value) > 0) return own_name[value];
        if (sbml.meaning.count(value) > 0) return sbml.meaning.at(value);
        return "(" + value + ")";
      };
      if (std::string s = placeholder("observableParameter", v.observable_overrides); !s.empty()) return s;
      if (std::string s = placeholder("noiseParameter", v.noise_overrides); !s.empty()) return s;
      if (const auto it = sbml.meaning.find(id); it != sbml.meaning.end()) return it->second;
      if (const auto it = own_name.find(id); it != own_name.end()) return it->second;
      throw InputError("unknown id " + in_quotes(id));
    };
    const auto translate = [&](const std::string& formula, const char* column) {
      return observable_expression(observable, formula, column, resolve);
    };
    const int copy = copies[v.observable]++;
    inline_model::ObservableDefinition d;
    d.output.name = copy == 0 ? observable.id : observable.id + "#" + std::to_string(copy + 1);
    d.output.description = observable.formula;
    d.formula.expression = translate(observable.formula, "observableFormula");
    outputs.push_back(d);
    // The noise: a number, or one parameter (fixed: its value; estimated: a noise level).
    const std::string noise = translate(observable.noise_formula, "noiseFormula");
    // Parsed over every name it may use: no name is a number (its value), one name alone a parameter.
    const inline_model::ParsedExpression parsed = inline_model::parse_expression(noise, declared);
    if (parsed.names_used.empty()) {
      const ObservationPtr constant =
          inline_model::make_expression_observation({{{"noise", "", ""}, {noise, 0, 0}}}, info, own, problem.path);
      const std::vector<double> zeros_x(static_cast<std::size_t>(n), 0.0), zeros_p(info.parameters.size(), 0.0),
          zeros_q(own.size(), 0.0);
      sigma[k] = constant->evaluate(0, 0.0, zeros_x.data(), zeros_p.data(), zeros_q.data(), nullptr, nullptr, nullptr);
      continue;
    }
    std::string id;
    if (parsed.root.kind == inline_model::Node::Kind::kName) {
      for (const auto& [petab_id, name] : own_name)
        if (name == parsed.root.text) id = petab_id;
      for (const std::string& p : sbml.parameter_ids)
        if (sbml.meaning.at(p) == parsed.root.text) id = p;
    }
    if (id.empty() || problem.parameter(id) == nullptr)
      throw InputError(CellLocation{observable.at.path, observable.at.line, "noiseFormula"}.text() + ": observable " +
                       in_quotes(observable.id) + ": noise formula '" + observable.noise_formula +
                       "' is, with its placeholders, '" + noise +
                       "': attain identify takes a noise level that is a number or one parameter of the "
                       "parameter table (not yet a formula of the states or of several parameters)");
    if (estimated(id))
      sigma_parameter[k] = id;
    else
      sigma[k] = value_of(id);
  }

  PetabIdentification out;
  IdentificationProblemData& d = out.problem;
  d.model = compiled.model;
  d.parameters = info.default_parameters();
  for (std::size_t j = 0; j < sbml.parameter_ids.size(); ++j)
    if (const PetabParameter* p = problem.parameter(sbml.parameter_ids[j])) d.parameters[j] = nominal_or_middle(*p);
  d.observation = inline_model::make_expression_observation(outputs, info, own, problem.path);
  d.observation_parameters = own_values;
  d.cvodes.bdf = true;
  d.cvodes.newton = true;
  d.cvodes.dopri5 = false;
  d.cvodes.rtol = 1e-8;
  d.cvodes.atol = 1e-12;
  d.cvodes.max_steps = 1000000;
  const int ny = static_cast<int>(variants.size());

  // Every place each estimated PEtab parameter acts.
  std::map<std::string, std::vector<EstimatedTarget>> places;
  for (std::size_t j = 0; j < sbml.parameter_ids.size(); ++j)
    if (estimated(sbml.parameter_ids[j]))
      places[sbml.parameter_ids[j]].push_back({EstimatedQuantity::kParameter, static_cast<int>(j), -1});
  for (std::size_t qi = 0; qi < own_ids.size(); ++qi)
    if (estimated(own_ids[qi])) {
      bool used = false;
      for (const auto& o : outputs) used = used || uses_name(o.formula.expression, own_name[own_ids[qi]]);
      if (used) places[own_ids[qi]].push_back({EstimatedQuantity::kObservationParameter, static_cast<int>(qi), -1});
    }
  for (int k = 0; k < ny; ++k)
    if (!sigma_parameter[static_cast<std::size_t>(k)].empty())
      places[sigma_parameter[static_cast<std::size_t>(k)]].push_back({EstimatedQuantity::kNoiseSigma, k, -1});

  const std::vector<double> no_states(static_cast<std::size_t>(n), 0.0);
  for (std::size_t e = 0; e < conditions.size(); ++e) {
    const PetabCondition& condition = *problem.condition(conditions[e]);
    Experiment x;
    x.name = condition.id;
    x.input = InputSignal::constant({});
    x.parameters = d.parameters;
    // Which estimated PEtab parameter each model parameter is in this experiment ("" none).
    std::vector<std::string> source(sbml.parameter_ids.size());
    for (std::size_t j = 0; j < sbml.parameter_ids.size(); ++j)
      if (estimated(sbml.parameter_ids[j])) source[j] = sbml.parameter_ids[j];
    std::vector<bool> set_by_condition(static_cast<std::size_t>(n), false);
    std::vector<double> state_value(static_cast<std::size_t>(n), NAN);
    for (const auto& [id, value] : condition.values) {
      const bool is_estimated = !value.parameter.empty() && estimated(value.parameter);
      const double number = value.parameter.empty() ? value.number : value_of(value.parameter);
      if (const int j = sbml.parameter_index(id); j >= 0) {
        if (is_estimated) {
          places[value.parameter].push_back({EstimatedQuantity::kParameter, j, static_cast<int>(e)});
          source[static_cast<std::size_t>(j)] = value.parameter;
        }
        if (!std::isnan(number)) x.parameters[static_cast<std::size_t>(j)] = number;
      } else if (const int i = sbml.state_index(id); i >= 0 && !std::isnan(number)) {
        set_by_condition[static_cast<std::size_t>(i)] = true;
        state_value[static_cast<std::size_t>(i)] = number;
        if (is_estimated) places[value.parameter].push_back({EstimatedQuantity::kInitialState, i, static_cast<int>(e)});
      }
    }
    // CVODES restarts at the times the rhs jumps (a dose at a condition's time). A switch time that is an
    // estimated parameter's would stay at its nominal value: not found in the collection's models so far.
    x.input = switch_input(sbml, x.parameters);
    for (int i = 0; i < n; ++i) {
      if (set_by_condition[static_cast<std::size_t>(i)]) {
        x.x0.push_back(state_value[static_cast<std::size_t>(i)]);
        continue;
      }
      // An initial value that is an estimated parameter itself is that unknown; another function of one is not
      // supported yet (its sensitivities would start from ∂x0/∂p).
      const std::string& expression = sbml.initial_values[static_cast<std::size_t>(i)].expression;
      for (std::size_t j = 0; j < sbml.parameter_ids.size(); ++j) {
        const std::string& id = source[j];
        if (id.empty() || !uses_name(expression, sbml.model.parameters[j].name)) continue;
        std::string bare = expression;
        while (bare.size() > 2 && bare.front() == '(' && bare.back() == ')') bare = bare.substr(1, bare.size() - 2);
        if (bare != sbml.model.parameters[j].name)
          throw InputError(sbml.path + ": the initial value of " +
                           in_quotes(sbml.state_ids[static_cast<std::size_t>(i)]) + " is " + expression +
                           ", a function of the estimated " + in_quotes(id) +
                           ": attain identify takes an initial value that is an estimated parameter itself, not yet "
                           "another function of one");
        places[id].push_back({EstimatedQuantity::kInitialState, i, static_cast<int>(e)});
      }
      x.x0.push_back(compiled.initial_values->evaluate(i, 0.0, no_states.data(), x.parameters.data(), nullptr, nullptr,
                                                       nullptr, nullptr));
    }
    // The data: the condition's measurement times, a column per variant.
    std::vector<double> times;
    for (const PetabMeasurement& m : problem.measurements)
      if (m.simulation == condition.id) times.push_back(m.time);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    x.data.t = times;
    x.data.y.assign(times.size() * static_cast<std::size_t>(ny), NAN);
    x.data.weights.assign(static_cast<std::size_t>(ny), 0.0);
    for (std::size_t r = 0; r < problem.measurements.size(); ++r) {
      const PetabMeasurement& m = problem.measurements[r];
      if (m.simulation != condition.id) continue;
      const std::size_t k =
          static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), m.time) - times.begin());
      x.data.y[k * static_cast<std::size_t>(ny) + static_cast<std::size_t>(row_variant[r])] = m.measurement;
      x.data.weights[static_cast<std::size_t>(row_variant[r])] = 1.0;
    }
    x.data.noise.kind = kind;
    x.data.noise.sigma = sigma;
    for (const Variant& v : variants) {
      const Transformation t = problem.observables[static_cast<std::size_t>(v.observable)].transformation;
      x.data.noise.transformation.push_back(t == Transformation::kLog     ? attain::Transformation::kLog
                                            : t == Transformation::kLog10 ? attain::Transformation::kLog10
                                                                          : attain::Transformation::kLinear);
    }
    d.experiments.push_back(std::move(x));
  }

  for (const PetabParameter& p : problem.parameters) {
    if (!p.estimate) continue;
    const auto it = places.find(p.id);
    if (it == places.end() || it->second.empty())
      throw InputError(p.at.text() + ": the estimated " + in_quotes(p.id) +
                       " acts nowhere attain identify can see (no model parameter, condition, formula, noise "
                       "level or initial value is it)");
    // A noise level and a parameter are not one unknown to the engine's σ rows.
    bool noise = false, other = false;
    for (const EstimatedTarget& t : it->second) (t.quantity == EstimatedQuantity::kNoiseSigma ? noise : other) = true;
    if (noise && other)
      throw InputError(p.at.text() + ": " + in_quotes(p.id) +
                       " is both a noise level and a parameter of the model or its formulas: not supported");
    EstimatedParameter e;
    e.name = p.id;
    e.quantity = it->second.front().quantity;
    e.index = it->second.front().index;
    e.experiment = it->second.front().experiment;
    e.also.assign(it->second.begin() + 1, it->second.end());
    e.lower = p.lower;
    e.upper = p.upper;
    // A noise level's bound of 0 (PEtab allows it on a linear scale): the engine's σ needs a positive one,
    // which carries its ln σ terms (IdentificationProblem::SigmaRow); 1e-12 of the upper bound.
    if (noise && !(e.lower > 0.0)) e.lower = 1e-12 * e.upper;
    e.scale = p.scale == Scale::kLinear ? ParameterScale::kLinear : ParameterScale::kLog;
    d.estimated.push_back(e);
    out.scales.push_back(p.scale);
  }
  if (d.estimated.empty()) throw InputError(problem.table_paths[0] + ": no parameter is estimated (estimate = 1)");
  out.words = "PEtab: " + std::to_string(problem.measurements.size()) + " measurements of " +
              std::to_string(problem.observables.size()) + " observable(s) in " + std::to_string(conditions.size()) +
              " condition(s), from " + problem.path;
  return out;
}

}  // namespace attain::petab
