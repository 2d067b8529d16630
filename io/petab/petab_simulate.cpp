// PEtab's simulation: per (pre-equilibration, simulation) condition pair, the model's
// parameters and initial state as the tables set them, CVODES to the measurements'
// times, and the formulas at each measurement.
#include "io/petab/petab_simulate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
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

// The shortest text that reads back to the same double.
std::string shortest(double value) {
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::string("nan");
}

// The placeholders a formula's text names with `prefix` for observable `id`, by number.
std::string placeholder(const std::string& prefix, int k, const std::string& id) {
  return prefix + std::to_string(k + 1) + "_" + id;
}

// How many placeholders observable o's formula (or noise formula) has: those the
// measurements set (every row sets them all), or, for an observable no row measures,
// those its formula names.
int count_placeholders(const PetabProblem& problem, int o, bool noise) {
  const PetabObservable& observable = problem.observables[static_cast<std::size_t>(o)];
  int count = placeholder_count(noise ? observable.noise_formula : observable.formula,
                                noise ? "noiseParameter" : "observableParameter", observable.id, observable.at);
  for (const PetabMeasurement& m : problem.measurements)
    if (problem.observable_index(m.observable) == o)
      count = std::max(count, static_cast<int>(noise ? m.noise_parameters.size() : m.observable_parameters.size()));
  return count;
}

double override_value(const Override& o, const std::map<std::string, double>& values) {
  return o.parameter.empty() ? o.number : values.at(o.parameter);
}

double condition_value(const ConditionValue& v, const std::map<std::string, double>& values) {
  return v.parameter.empty() ? v.number : values.at(v.parameter);
}

// What a condition makes of the model: its parameters, and the initial values it sets.
struct ConditionSetting {
  std::vector<double> p;
  std::vector<double> x0;        // the model's initial state under p, with the condition's values put in
  std::vector<bool> sets_state;  // whether the condition gives state i a value (not NaN)
};

ConditionSetting setting_of(const PetabProblem& problem, const PetabModel& compiled, const PetabCondition& condition,
                            const std::map<std::string, double>& values) {
  const SbmlModel& sbml = problem.sbml;
  ConditionSetting s;
  for (const Parameter& parameter : sbml.model.parameters) s.p.push_back(parameter.default_value);
  for (std::size_t j = 0; j < sbml.parameter_ids.size(); ++j)
    if (const auto it = values.find(sbml.parameter_ids[j]); it != values.end()) s.p[j] = it->second;
  const int n = compiled.model->num_states();
  s.sets_state.assign(static_cast<std::size_t>(n), false);
  std::vector<double> state_value(static_cast<std::size_t>(n), NAN);
  for (const auto& [id, v] : condition.values) {
    const double value = condition_value(v, values);
    if (const int j = sbml.parameter_index(id); j >= 0) {
      if (!std::isnan(value)) s.p[static_cast<std::size_t>(j)] = value;
    } else if (const int i = sbml.state_index(id); i >= 0) {
      if (!std::isnan(value)) {
        s.sets_state[static_cast<std::size_t>(i)] = true;
        state_value[static_cast<std::size_t>(i)] = value;
      }
    }
  }
  for (std::size_t j = 0; j < s.p.size(); ++j)
    if (std::isnan(s.p[j]))
      throw InputError(condition.at.text() + ": in condition " + in_quotes(condition.id) + " the model's " +
                       in_quotes(sbml.parameter_ids[j]) +
                       " has no value (the model gives none and neither do the tables)");
  const std::vector<double> no_states(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    s.x0.push_back(s.sets_state[static_cast<std::size_t>(i)]
                       ? state_value[static_cast<std::size_t>(i)]
                       : compiled.initial_values->evaluate(i, 0.0, no_states.data(), s.p.data(), nullptr, nullptr,
                                                           nullptr, nullptr));
    if (!std::isfinite(s.x0.back()))
      throw NumericalError("condition " + in_quotes(condition.id) + ": the initial value of " +
                           in_quotes(sbml.state_ids[static_cast<std::size_t>(i)]) + " is " +
                           std::to_string(s.x0.back()));
  }
  return s;
}

// The steady state from x0 under p: CVODES to growing times until every |ẋ_i| is below
// atol + rtol |x_i| (PEtab's steady state, as AMICI's simulation mode finds it).
std::vector<double> steady_state(const PetabModel& compiled, const CvodesOptions& options, const std::vector<double>& p,
                                 const std::vector<double>& x0, const std::string& condition) {
  const int n = compiled.model->num_states();
  std::vector<double> times;
  for (double t = 1.0; t <= 1e12; t *= 10.0) times.push_back(t);
  CvodesOptions o = options;
  o.max_steps = std::max(o.max_steps, 1000000L);
  CvodesSensitivityIntegrator integrator(compiled.model.dynamics(), {}, o);
  std::vector<double> x(times.size() * static_cast<std::size_t>(n));
  const IntegrationStatus st =
      integrator.integrate(p.data(), x0.data(), InputSignal::constant({}), times, x.data(), nullptr);
  // A failure late (blow-up after a long plateau) still leaves the times before it written.
  std::vector<double> dx(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double* xk = x.data() + k * static_cast<std::size_t>(n);
    compiled.model.dynamics()->rhs(times[k], xk, nullptr, p.data(), dx.data());
    bool steady = true;
    for (int i = 0; i < n; ++i)
      steady = steady && std::fabs(dx[static_cast<std::size_t>(i)]) <= 1e-12 + 1e-10 * std::fabs(xk[i]);
    if (steady) return {xk, xk + n};
    if (!st.ok && k + 1 == times.size()) break;
  }
  throw NumericalError("condition " + in_quotes(condition) + ": no steady state reached by t = 1e12" +
                       (st.ok ? std::string() : " (" + st.message + ")"));
}

}  // namespace

namespace {

// A parameter expression's value (numbers, parameters, + - * / ^ and the common functions); NaN
// when it names a state or t, or a function this does not know.
double value_of_node(const inline_model::Node& node, const std::map<std::string, double>& parameters) {
  using Kind = inline_model::Node::Kind;
  const auto arg = [&](std::size_t k) { return value_of_node(node.args.at(k), parameters); };
  switch (node.kind) {
    case Kind::kNumber:
      return node.value;
    case Kind::kName: {
      const auto it = parameters.find(node.text);
      return it == parameters.end() ? NAN : it->second;
    }
    case Kind::kNegate:
      return -arg(0);
    case Kind::kPlus:
      return arg(0);
    case Kind::kBinary: {
      const double a = arg(0), b = arg(1);
      switch (node.text.at(0)) {
        case '+':
          return a + b;
        case '-':
          return a - b;
        case '*':
          return a * b;
        case '/':
          return a / b;
        default:
          return std::pow(a, b);
      }
    }
    case Kind::kCall: {
      const std::string& f = node.text;
      if (node.args.size() == 1) {
        const double a = arg(0);
        if (f == "exp") return std::exp(a);
        if (f == "log") return std::log(a);
        if (f == "log10") return std::log10(a);
        if (f == "sqrt") return std::sqrt(a);
        if (f == "abs") return std::fabs(a);
      } else if (node.args.size() == 2) {
        const double a = arg(0), b = arg(1);
        if (f == "pow") return std::pow(a, b);
        if (f == "min") return std::min(a, b);
        if (f == "max") return std::max(a, b);
      }
      return NAN;
    }
  }
  return NAN;
}

void collect_switches(const inline_model::Node& node, const std::map<std::string, double>& parameters,
                      std::vector<double>& out) {
  using Kind = inline_model::Node::Kind;
  if (node.kind == Kind::kCall && node.args.size() == 2 &&
      (node.text == "lt" || node.text == "le" || node.text == "gt" || node.text == "ge")) {
    for (int side = 0; side < 2; ++side) {
      const inline_model::Node& a = node.args[static_cast<std::size_t>(side)];
      const inline_model::Node& b = node.args[static_cast<std::size_t>(1 - side)];
      if (a.kind == Kind::kName && a.text == "t") {
        const double x = value_of_node(b, parameters);
        if (std::isfinite(x) && x > 0) out.push_back(x);
      }
    }
  }
  for (const inline_model::Node& a : node.args) collect_switches(a, parameters, out);
}

}  // namespace

std::vector<double> switch_times(const SbmlModel& sbml, const std::vector<double>& p) {
  inline_model::Declarations declared;
  std::map<std::string, double> parameters;
  for (const NamedQuantity& q : sbml.model.states) declared.states.push_back(q.name);
  for (std::size_t j = 0; j < sbml.model.parameters.size(); ++j) {
    declared.parameters.push_back(sbml.model.parameters[j].name);
    parameters[sbml.model.parameters[j].name] = p.at(j);
  }
  std::vector<double> times;
  for (const inline_model::Equation& equation : sbml.model.rhs)
    collect_switches(inline_model::parse_expression(equation.expression, declared).root, parameters, times);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  return times;
}

InputSignal switch_input(const SbmlModel& sbml, const std::vector<double>& p) {
  std::vector<double> breakpoints = {0.0};
  for (const double t : switch_times(sbml, p)) breakpoints.push_back(t);
  return InputSignal::piecewise_constant(std::move(breakpoints), {}, 0);
}

CvodesOptions petab_integrator() {
  CvodesOptions o;
  o.bdf = true;
  o.newton = true;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  o.max_steps = 1000000;
  return o;
}

namespace {

// The formulas of `problem` over the model `info` describes (its states and parameters).
void translate_formulas(const PetabProblem& problem, const ModelInfo& info, PetabModel& compiled) {
  const SbmlModel& sbml = problem.sbml;

  {
    std::vector<inline_model::ObservableDefinition> initial;
    for (std::size_t i = 0; i < sbml.state_ids.size(); ++i)
      initial.push_back({{"x0_" + sbml.model.states[i].name, "", ""}, sbml.initial_values[i]});
    compiled.initial_values = inline_model::make_expression_observation(initial, info, {}, sbml.path);
  }

  // q: the parameter table's ids that are not the model's, then every placeholder.
  std::map<std::string, std::string> own_name;  // PEtab id -> inline name
  std::set<std::string> taken;
  for (const NamedQuantity& s : info.states) taken.insert(s.name);
  for (const Parameter& p : info.parameters) taken.insert(p.name);
  std::vector<Parameter> own;
  const auto add_own = [&](const std::string& id) {
    if (own_name.count(id) > 0) return;
    std::string name = id;
    while (!is_inline_name(name) || taken.count(name) > 0) name += "_";
    taken.insert(name);
    own_name[id] = name;
    Parameter q;
    q.name = name;
    q.default_value = NAN;
    own.push_back(q);
    compiled.formula_parameter_ids.push_back(id);
  };
  for (const PetabParameter& p : problem.parameters)
    if (sbml.kind.count(p.id) == 0) add_own(p.id);
  for (std::size_t o = 0; o < problem.observables.size(); ++o) {
    const std::string& id = problem.observables[o].id;
    for (int k = 0; k < count_placeholders(problem, static_cast<int>(o), false); ++k)
      add_own(placeholder("observableParameter", k, id));
    for (int k = 0; k < count_placeholders(problem, static_cast<int>(o), true); ++k)
      add_own(placeholder("noiseParameter", k, id));
  }

  std::vector<inline_model::ObservableDefinition> formulas;
  for (const PetabObservable& observable : problem.observables) {
    const NameResolver resolve = [&](const std::string& id) -> std::string {
      if (const auto it = sbml.meaning.find(id); it != sbml.meaning.end()) return it->second;
      if (const auto it = own_name.find(id); it != own_name.end()) return it->second;
      throw InputError("unknown id " + in_quotes(id) +
                       " (neither the model's, the parameter table's nor a placeholder the measurements set)");
    };
    const auto translate = [&](const std::string& formula, const char* column) {
      return observable_expression(observable, formula, column, resolve);
    };
    formulas.push_back({{observable.id, "", ""}, {translate(observable.formula, "observableFormula"), 0, 0}});
    formulas.push_back(
        {{"noise of " + observable.id, "", ""}, {translate(observable.noise_formula, "noiseFormula"), 0, 0}});
  }
  try {
    compiled.formulas = inline_model::make_expression_observation(formulas, info, own, problem.path);
  } catch (const InputError& e) {
    throw InputError(problem.table_paths[2] + ": " + e.what());
  }
}

}  // namespace

PetabCheck check_petab(const PetabProblem& problem) {
  PetabCheck check;
  check.source = inline_model::generate_model_source(problem.sbml.model);
  // The compiled model's info has these names and sizes: what the formulas are translated over.
  ModelInfo info;
  info.name = problem.sbml.model.name;
  info.states = problem.sbml.model.states;
  info.parameters = problem.sbml.model.parameters;
  translate_formulas(problem, info, check.translated);
  return check;
}

PetabModel compile_petab_model(const PetabProblem& problem, const ModelBuild& build) {
  PetabCheck check = check_petab(problem);
  PetabModel compiled = std::move(check.translated);
  compiled.model = build(check.source, problem.sbml.model.name);
  return compiled;
}

PetabSimulation simulate_petab(const PetabProblem& problem, const PetabModel& compiled,
                               const std::map<std::string, double>& values, const CvodesOptions& options) {
  const int n = compiled.model->num_states();
  PetabSimulation out;
  out.rows.resize(problem.measurements.size());
  // q's values shared by every row: the parameter table's non-model ids.
  const int nq = compiled.formulas->num_parameters();
  std::vector<double> q_base(static_cast<std::size_t>(nq), NAN);
  std::map<std::string, int> q_index;
  for (int j = 0; j < nq; ++j) {
    const std::string& id = compiled.formula_parameter_ids[static_cast<std::size_t>(j)];
    q_index[id] = j;
    if (const auto it = values.find(id); it != values.end()) q_base[static_cast<std::size_t>(j)] = it->second;
  }

  // The condition pairs, in order of first appearance.
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const PetabMeasurement& m : problem.measurements) {
    const std::pair<std::string, std::string> pair{m.preequilibration, m.simulation};
    if (std::find(pairs.begin(), pairs.end(), pair) == pairs.end()) pairs.push_back(pair);
  }
  for (const auto& [pre, sim] : pairs) {
    const ConditionSetting simulation = setting_of(problem, compiled, *problem.condition(sim), values);
    std::vector<double> x0 = simulation.x0;
    if (!pre.empty()) {
      const ConditionSetting before = setting_of(problem, compiled, *problem.condition(pre), values);
      const std::vector<double> settled = steady_state(compiled, options, before.p, before.x0, pre);
      // What the simulation condition sets starts anew; the rest goes on from the steady state.
      for (int i = 0; i < n; ++i)
        if (!simulation.sets_state[static_cast<std::size_t>(i)]) x0[static_cast<std::size_t>(i)] = settled[i];
    }
    std::vector<double> times;
    bool at_steady_state = false;
    for (const PetabMeasurement& m : problem.measurements)
      if (m.preequilibration == pre && m.simulation == sim) {
        if (std::isinf(m.time))
          at_steady_state = true;
        else
          times.push_back(m.time);
      }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    std::vector<double> x(times.size() * static_cast<std::size_t>(n));
    const std::string which = pre.empty() ? in_quotes(sim) : in_quotes(pre) + " then " + in_quotes(sim);
    if (!times.empty()) {
      CvodesSensitivityIntegrator integrator(compiled.model.dynamics(), {}, options);
      const IntegrationStatus st = integrator.integrate(
          simulation.p.data(), x0.data(), switch_input(problem.sbml, simulation.p), times, x.data(), nullptr);
      if (!st.ok) throw NumericalError("condition " + which + ": the integration failed: " + st.message);
    }
    std::vector<double> settled;
    if (at_steady_state) settled = steady_state(compiled, options, simulation.p, x0, sim);

    for (std::size_t r = 0; r < problem.measurements.size(); ++r) {
      const PetabMeasurement& m = problem.measurements[r];
      if (m.preequilibration != pre || m.simulation != sim) continue;
      const int o = problem.observable_index(m.observable);
      const PetabObservable& observable = problem.observables[static_cast<std::size_t>(o)];
      std::vector<double> q = q_base;
      for (std::size_t k = 0; k < m.observable_parameters.size(); ++k)
        q[static_cast<std::size_t>(q_index.at(placeholder("observableParameter", static_cast<int>(k), m.observable)))] =
            override_value(m.observable_parameters[k], values);
      for (std::size_t k = 0; k < m.noise_parameters.size(); ++k)
        q[static_cast<std::size_t>(q_index.at(placeholder("noiseParameter", static_cast<int>(k), m.observable)))] =
            override_value(m.noise_parameters[k], values);
      const double* xk = std::isinf(m.time)
                             ? settled.data()
                             : x.data() + (std::lower_bound(times.begin(), times.end(), m.time) - times.begin()) * n;
      const double t = std::isinf(m.time) ? 0.0 : m.time;
      MeasurementSimulation& row = out.rows[r];
      row.simulation =
          compiled.formulas->evaluate(2 * o, t, xk, simulation.p.data(), q.data(), nullptr, nullptr, nullptr);
      row.sigma =
          compiled.formulas->evaluate(2 * o + 1, t, xk, simulation.p.data(), q.data(), nullptr, nullptr, nullptr);
      if (!(row.sigma > 0.0) || !std::isfinite(row.sigma))
        throw InputError(m.at.text() + ": the noise formula '" + observable.noise_formula + "' of observable " +
                         in_quotes(observable.id) + " gives sigma = " + shortest(row.sigma) +
                         " (a noise level must be positive and finite)");
      const auto transform = [&](double v) {
        return observable.transformation == Transformation::kLinear ? v
               : observable.transformation == Transformation::kLog  ? std::log(v)
                                                                    : std::log10(v);
      };
      row.residual = (transform(row.simulation) - transform(m.measurement)) / row.sigma;
      out.chi2 += row.residual * row.residual;
      // The density of the measurement itself: a transformed observable's includes the
      // transformation's derivative, 1/m or 1/(m ln 10).
      const double jacobian = observable.transformation == Transformation::kLinear ? 1.0
                              : observable.transformation == Transformation::kLog  ? m.measurement
                                                                                   : m.measurement * std::numbers::ln10;
      if (observable.distribution == NoiseDistribution::kNormal)
        out.llh -= 0.5 * std::log(2.0 * std::numbers::pi * row.sigma * row.sigma * jacobian * jacobian) +
                   0.5 * row.residual * row.residual;
      else
        out.llh -= std::log(2.0 * row.sigma * jacobian) + std::fabs(row.residual);
    }
  }
  return out;
}

std::string simulation_table(const PetabProblem& problem, const PetabSimulation& simulation) {
  std::ostringstream out;
  for (std::size_t k = 0; k < problem.measurement_header.size(); ++k)
    out << (k ? "\t" : "")
        << (problem.measurement_header[k] == "measurement" ? std::string("simulation") : problem.measurement_header[k]);
  out << "\n";
  for (std::size_t r = 0; r < problem.measurements.size(); ++r) {
    const PetabMeasurement& m = problem.measurements[r];
    for (std::size_t k = 0; k < problem.measurement_header.size(); ++k) {
      out << (k ? "\t" : "");
      if (problem.measurement_header[k] == "measurement")
        out << shortest(simulation.rows[r].simulation);
      else
        out << m.cells[k];
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace attain::petab
