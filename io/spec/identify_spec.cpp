#include "io/spec/identify_spec.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/spec/spec_common.hpp"
#include "io/spec/toml_reader.hpp"
#include "models/inline/expression.hpp"
#include "models/inline/observables.hpp"

namespace attain::spec {

namespace {

IdentifySpec read(const std::shared_ptr<SpecFile>& spec_file, const ModelRegistry& registry);

}  // namespace

IdentifySpec read_identify_spec(const std::string& path, const ModelRegistry& registry) {
  return read(std::make_shared<SpecFile>(path), registry);
}

IdentifySpec read_identify_spec_text(const std::string& path, std::string text, const ModelRegistry& registry) {
  return read(std::make_shared<SpecFile>(path, std::move(text)), registry);
}

namespace {

// The known input u(t) from `input` (absent: only a model without controls may omit it).
InputSignal read_input(std::optional<TableReader> input, const ModelInfo& info, const std::string& where_missing) {
  const int m = info.num_controls();
  if (m == 0) {
    if (input) input->reject_unknown_keys({});
    return InputSignal::constant({});
  }
  if (!input) throw InputError(where_missing + " has no input table (the known u(t))");
  InputSignal signal;
  const std::string kind = input->choice("kind", {"constant", "piecewise_constant", "sines"}, "piecewise_constant");
  const std::string table = "[" + input->name() + "] ";
  try {
    if (kind == "constant") {
      signal = InputSignal::constant(input->numbers("value"));
      input->reject_unknown_keys({"kind", "value"});
    } else if (kind == "piecewise_constant") {
      const std::vector<double> times = input->numbers("times");
      const std::vector<double> flat = input->numbers("values");
      signal = InputSignal::piecewise_constant(times, flat, m);
      input->reject_unknown_keys({"kind", "times", "values"});
    } else if (kind == "sines") {
      signal = InputSignal::sines(input->numbers("offset"), input->numbers("amplitude"), input->numbers("frequency"),
                                  input->numbers("phase"));
      input->reject_unknown_keys({"kind", "offset", "amplitude", "frequency", "phase"});
    }
  } catch (const InputError& e) {
    // Located already ("spec.toml:12: [input] …") or not: the file and table once.
    const std::string what = e.what();
    throw InputError(what.rfind(input->file(), 0) == 0 ? what : input->file() + ": " + table + what);
  }
  if (signal.num_controls() != m)
    throw InputError(input->file() + ": " + table + "gives " + std::to_string(signal.num_controls()) +
                     " controls; model '" + info.name + "' has " + std::to_string(m));
  return signal;
}

// An experiment's [data] table: where its data are (the source) and how they are weighed.
void read_data_table(std::optional<TableReader> data, const IdentificationProblemData& d, const std::string& spec_path,
                     const std::vector<double>& parameters, const std::vector<double>& observation_parameters,
                     const std::string& where_missing, Observations& o, DataSource& source) {
  const ModelInfo& info = d.model->info();
  const int n = d.num_observables();
  const std::string column_word = d.observation ? "observable" : "state";
  if (!data) throw InputError(where_missing + " has no data table (file = … or synthesize = true)");
  const std::string file_name = data->string_or("file", "");
  if (!file_name.empty()) {
    // Relative to the spec's folder, so a study moves as one folder.
    std::string full = file_name;
    const auto slash = spec_path.find_last_of('/');
    if (file_name.front() != '/' && slash != std::string::npos) full = spec_path.substr(0, slash + 1) + file_name;
    source.file = full;
    source.dataset = data->string_or("dataset", "");
    source.words = source.dataset.empty() ? full : full + ":" + source.dataset;
  } else {
    source.true_parameters = parameters;
    source.true_observation_parameters = observation_parameters;
    if (auto t = data->table("true_parameters"))
      read_parameter_overrides(*t, info, source.true_parameters, d.observation.get(),
                               &source.true_observation_parameters);
    const double t_end = data->number("t_end");
    const int samples = data->integer("samples");
    if (!(t_end > 0.0)) throw InputError(data->where("t_end") + ": must be positive");
    if (samples < 1) throw InputError(data->where("samples") + ": must be at least 1");
    // Synthesised before any memory check could run: 10 million is already 80 MB a state.
    if (samples > 10000000)
      throw InputError(data->where("samples") + ": " + std::to_string(samples) +
                       " is more than the 10000000 samples attain synthesises (read larger data from a file)");
    source.noise = data->numbers_or("noise", {});
    if (!source.noise.empty() && static_cast<int>(source.noise.size()) != n)
      throw InputError(data->where("noise") + ": one standard deviation per " + column_word + " (" + std::to_string(n) +
                       ")");
    const int seed = data->integer_or("seed", 1);
    source.seed = static_cast<std::uint64_t>(seed);
    for (int k = 1; k <= samples; ++k) o.t.push_back(t_end * k / samples);
    source.words = source.noise.empty()
                       ? std::string("synthesized from the true parameters, noise-free")
                       : "synthesized from the true parameters, Gaussian noise (seed " + std::to_string(seed) + ")";
    source.write = data->string_or("write", "");
  }
  o.weights = data->numbers_or("weights", std::vector<double>(n, 1.0));
  o.integral = data->choice("form", {"sum", "integral"}, "sum") == "integral";
  data->reject_unknown_keys(
      {"file", "dataset", "true_parameters", "t_end", "samples", "noise", "seed", "write", "weights", "form"});
}

// A study's experiment names: letters, digits and '_' (they end parameter names, "k@name").
void check_experiment_name(TableReader& t, const std::string& name, const std::vector<Experiment>& before) {
  const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
  if (!word) throw InputError(t.where("name") + ": '" + name + "' is not a name (letters, digits and _)");
  // The results file keeps each experiment as a group of its name beside the layout's own.
  if (name == "attributes")
    throw InputError(t.where("name") + ": 'attributes' is the results file's own name here; choose another");
  for (const Experiment& e : before)
    if (e.name == name) throw InputError(t.where("name") + ": two experiments are named '" + name + "'");
}

// An estimated name: "k" (a model parameter, or an observable's own), "x0.<state>" (an
// initial state), "sigma.<observable>" (the noise's σ of an observable: a state without
// [observables]), each optionally "…@<experiment>": the unknown of that experiment alone.
EstimatedParameter parse_estimated_name(TableReader& est, const std::string& full, const IdentificationProblemData& d) {
  const ModelInfo& info = d.model->info();
  const std::vector<Experiment>& experiments = d.experiments;
  EstimatedParameter e;
  e.name = full;
  std::string name = full;
  const std::size_t at = full.find('@');
  if (at != std::string::npos) {
    name = full.substr(0, at);
    const std::string experiment = full.substr(at + 1);
    std::string known;
    for (std::size_t k = 0; k < experiments.size(); ++k) {
      known += (known.empty() ? "" : ", ") + experiments[k].name;
      if (experiments[k].name == experiment) e.experiment = static_cast<int>(k);
    }
    if (experiments.size() == 1 && experiments[0].name.empty())
      throw InputError(est.where("names") + ": '" + full +
                       "' names an experiment, but the spec has one ([problem]); a study's experiments are "
                       "[[experiment]] tables");
    if (e.experiment < 0)
      throw InputError(est.where("names") + ": '" + full + "': the study has no experiment '" + experiment +
                       "' (its experiments: " + known + ")");
  }
  const auto state_of = [&](const std::string& prefix) {
    const std::string state = name.substr(prefix.size());
    const int i = info.state_index(state);
    if (i < 0) {
      std::string known;
      for (const auto& x : info.states) known += (known.empty() ? "" : ", ") + x.name;
      throw InputError(est.where("names") + ": '" + full + "': model '" + info.name + "' has no state '" + state +
                       "' (its states: " + known + ")");
    }
    return i;
  };
  if (name.rfind("x0.", 0) == 0) {
    e.quantity = EstimatedQuantity::kInitialState;
    e.index = state_of("x0.");
  } else if (name.rfind("sigma.", 0) == 0 && d.observation) {
    e.quantity = EstimatedQuantity::kNoiseSigma;
    const std::string observable = name.substr(6);
    e.index = d.observation->output_index(observable);
    if (e.index < 0) {
      std::string known;
      for (const auto& y : d.observation->outputs()) known += (known.empty() ? "" : ", ") + y.name;
      throw InputError(est.where("names") + ": '" + full + "': the spec has no observable '" + observable +
                       "' (its [observables]: " + known + ")");
    }
  } else if (name.rfind("sigma.", 0) == 0) {
    e.quantity = EstimatedQuantity::kNoiseSigma;
    e.index = state_of("sigma.");
  } else if (d.observation && d.observation->parameter_index(name) >= 0) {
    e.quantity = EstimatedQuantity::kObservationParameter;
    e.index = d.observation->parameter_index(name);
  } else {
    e.index = info.parameter_index(name);
    if (e.index < 0) {
      std::string known;
      for (const auto& q : info.parameters) known += (known.empty() ? "" : ", ") + q.name;
      if (d.observation)
        for (const auto& q : d.observation->parameters()) known += (known.empty() ? "" : ", ") + q.name;
      throw InputError(est.where("names") + ": model '" + info.name + "' has no parameter '" + name +
                       "' (its parameters" + (d.observation ? " and the observables'" : "") + ": " + known +
                       "; an initial state is x0.<state>, a noise level sigma." +
                       (d.observation ? "<observable>" : "<state>") + ")");
    }
  }
  return e;
}

// [observables] NAME = "h(t, x, p, q)", in the order of the data's columns, with their own
// parameters in [observable_parameters] NAME = value: the observation function. Without
// [observables] the data observe the states.
void read_observables(TableReader& root, IdentificationProblemData& d) {
  std::vector<Parameter> own;
  auto own_table = root.table("observable_parameters");
  if (own_table) {
    if (!root.has("observables"))
      throw InputError(root.where("observable_parameters") +
                       ": parameters of observables, but the spec has no [observables] (name = \"expression\")");
    for (const auto& [name, value] : own_table->all_numbers()) {
      Parameter q;
      q.name = name;
      q.unit = "1";
      q.default_value = value;
      own.push_back(q);
    }
  }
  auto table = root.table("observables");
  if (!table) return;
  std::vector<inline_model::ObservableDefinition> observables;
  for (const std::string& name : table->keys()) {
    const toml::value& v = table->value(name);
    if (!v.is_string()) throw InputError(table->where(name) + ": expected an expression in quotes, h(t, x, p)");
    // Its name heads a column of the data and names its noise (sigma.<name>): a word.
    const bool word = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!word) throw InputError(table->where(name) + ": '" + name + "' is not a name (letters, digits and _)");
    inline_model::ObservableDefinition o;
    o.output.name = name;
    o.output.unit = "1";
    o.output.description = v.as_string().str;  // the formula, as the results file keeps it
    o.formula = {v.as_string().str, static_cast<int>(v.location().line()), static_cast<int>(v.location().column())};
    observables.push_back(std::move(o));
  }
  if (observables.empty())
    throw InputError(root.where("observables") + ": names no observable (name = \"expression\")");
  try {
    d.observation = inline_model::make_expression_observation(observables, d.model->info(), own, table->file());
  } catch (const inline_model::InlineModelError&) {
    throw;  // located already: the file, line and column of the offending token
  } catch (const inline_model::DeclarationError& e) {
    const bool own_name = std::any_of(own.begin(), own.end(), [&](const Parameter& q) { return q.name == e.name(); });
    throw InputError((own_name ? own_table->where(e.name()) : table->where(e.name())) + ": " + e.what());
  }
  for (const Parameter& q : own) d.observation_parameters.push_back(q.default_value);
}

IdentifySpec read(const std::shared_ptr<SpecFile>& spec_file, const ModelRegistry& registry) {
  SpecFile& file = *spec_file;
  const std::string& path = file.path();
  TableReader root = file.root();
  IdentifySpec s;
  s.file = spec_file;
  s.path = path;
  s.text = file.text();
  const SpecHeader header = read_spec_header(root, registry);
  const ModelPtr& model = header.model;
  s.model = model->name();
  s.model_library = header.model_library;
  const ModelInfo& info = model->info();
  MultiStartConfig& c = s.config;
  IdentificationProblemData& d = c.problem;
  d.model = model;
  d.parameters = header.parameters;
  read_observables(root, d);

  // One experiment ([problem], [input], [data]) or a study's [[experiment]] tables.
  std::vector<TableReader> experiments = root.tables("experiment");
  if (experiments.empty()) {
    auto problem = root.table("problem");
    if (!problem) throw InputError(path + ": the spec has no [problem] table (x0), nor [[experiment]] tables");
    Experiment& x = d.experiments.emplace_back();
    x.x0 = problem->numbers("x0");  // its length is the problem's to check
    problem->reject_unknown_keys({"x0"});
    x.input = read_input(root.table("input"), info, path + ": the spec");
    read_data_table(root.table("data"), d, path, d.parameters, d.observation_parameters, path + ": the spec", x.data,
                    s.data.emplace_back());
    s.data_source = s.data.back().words;
  } else {
    for (const char* single : {"problem", "input", "data"})
      if (root.has(single))
        throw InputError(root.where(single) + ": a study of [[experiment]] tables gives each experiment its own " +
                         (std::string(single) == "problem" ? std::string("x0") : single) +
                         " inside its table ([experiment." + (std::string(single) == "problem" ? "…" : single) +
                         "]), not [" + single + "]");
    for (TableReader& t : experiments) {
      Experiment x;
      x.name = t.string("name");
      check_experiment_name(t, x.name, d.experiments);
      x.x0 = t.numbers("x0");
      x.parameters = d.parameters;
      x.observation_parameters = d.observation_parameters;
      if (auto p = t.table("parameters"))
        read_parameter_overrides(*p, info, x.parameters, d.observation.get(), &x.observation_parameters);
      const std::string where = path + ": [[experiment]] '" + x.name + "'";
      x.input = read_input(t.table("input"), info, where);
      read_data_table(t.table("data"), d, path, x.parameters, x.observation_parameters, where, x.data,
                      s.data.emplace_back());
      t.reject_unknown_keys({"name", "x0", "parameters", "input", "data"});
      s.data_source += (s.data_source.empty() ? "" : "; ") + x.name + ": " + s.data.back().words;
      d.experiments.push_back(std::move(x));
    }
  }
  for (const DataSource& source : s.data)
    if (!source.file.empty()) s.data_paths.push_back(source.file);

  auto est = root.table("estimate");
  if (!est) throw InputError(path + ": the spec has no [estimate] table (names, lower, upper)");
  std::vector<std::string> names = est->strings_or("names", {});
  if (names.empty()) throw InputError(est->where("names") + ": give at least one parameter to estimate");
  const std::vector<double> lower = est->numbers("lower"), upper = est->numbers("upper");
  const std::vector<std::string> scales =
      est->choices("scale", {"linear", "log"}, std::vector<std::string>(names.size(), "linear"));
  for (const auto* v : {&lower, &upper})
    if (v->size() != names.size())
      throw InputError(est->where(v == &lower ? "lower" : "upper") + ": has " + std::to_string(v->size()) +
                       " values for " + std::to_string(names.size()) + " names");
  if (scales.size() != names.size())
    throw InputError(est->where("scale") + ": has " + std::to_string(scales.size()) + " values for " +
                     std::to_string(names.size()) + " names");
  // Bounds, scales and repeated names are the problem's to check (IdentificationProblem).
  for (std::size_t j = 0; j < names.size(); ++j) {
    // "a+b": one unknown in several places (one noise level for two observables, one initial
    // state for two experiments), each place named as a name of its own would be.
    EstimatedParameter e;
    std::size_t from = 0;
    while (true) {
      const std::size_t plus = names[j].find('+', from);
      const std::string part = names[j].substr(from, plus == std::string::npos ? std::string::npos : plus - from);
      if (part.empty())
        throw InputError(est->where("names") + ": '" + names[j] +
                         "': an empty name around '+' (\"a+b\" is one unknown of a and b)");
      const EstimatedParameter place = parse_estimated_name(*est, part, d);
      if (from == 0) {
        e = place;
      } else {
        if (place.is_noise_level() != e.is_noise_level())
          throw InputError(est->where("names") + ": '" + names[j] +
                           "' joins a noise level with a parameter or state: one unknown is one kind of thing");
        e.also.push_back({place.quantity, place.index, place.experiment});
      }
      if (plus == std::string::npos) break;
      from = plus + 1;
    }
    e.name = names[j];
    e.lower = lower[j];
    e.upper = upper[j];
    e.scale = scales[j] == "log" ? ParameterScale::kLog : ParameterScale::kLinear;
    d.estimated.push_back(std::move(e));
  }
  est->reject_unknown_keys({"names", "lower", "upper", "scale"});
  // A shared estimate would silently replace an experiment's own value of it (while its
  // synthetic data were made with that value): the experiment's own unknown is name@experiment.
  for (const EstimatedParameter& e : d.estimated)
    for (const EstimatedTarget& t : e.targets())
      for (const Experiment& x : d.experiments)
        if (t.experiment < 0 && !x.name.empty() &&
            ((t.quantity == EstimatedQuantity::kParameter && x.parameters[t.index] != d.parameters[t.index]) ||
             (t.quantity == EstimatedQuantity::kObservationParameter &&
              x.observation_parameters[t.index] != d.observation_parameters[t.index])))
          throw InputError(est->where("names") + ": '" + e.name +
                           "' is estimated for every experiment, but experiment '" + x.name +
                           "' sets its own value of it ([experiment.parameters]): estimate '" + e.name + "@" + x.name +
                           "' for that experiment, or leave its value out");

  // No integrator named: the model's stiffness chooses (ModelInfo::stiffness).
  const bool non_stiff = info.stiffness == Stiffness::kNonStiff;
  const std::string model_default = to_string(non_stiff ? IntegratorMethod::kDopri5 : IntegratorMethod::kCvodesBdf);
  d.cvodes.dopri5 = non_stiff;
  s.integrator_from_model = !root.has("integrator") && !root.has("cvodes");
  auto integ = root.table("integrator");
  if (integ) {
    if (root.table("cvodes"))
      throw InputError(path +
                       ": [integrator] and [cvodes] both choose the integrator: keep one ([integrator] "
                       "method = \"cvodes_bdf\" is [cvodes] method = \"bdf\")");
    std::vector<std::string> methods;
    for (IntegratorMethod m : kIntegratorMethods) methods.emplace_back(to_string(m));
    set_integrator_method(d.cvodes, *parse_integrator_method(integ->choice("method", methods, model_default)));
    d.cvodes.rtol = integ->number_or("rtol", d.cvodes.rtol);
    d.cvodes.atol = integ->number_or("atol", d.cvodes.atol);
    d.cvodes.newton =
        integ->choice("iteration", {"newton", "fixed_point"}, d.cvodes.bdf ? "newton" : "fixed_point") == "newton";
    integ->reject_unknown_keys({"method", "rtol", "atol", "iteration"});
    file.validate([&] { d.cvodes.validate(); });
  }
  auto cv = root.table("cvodes");
  if (cv) {
    d.cvodes.dopri5 = false;
    d.cvodes.rtol = cv->number_or("rtol", d.cvodes.rtol);
    d.cvodes.atol = cv->number_or("atol", d.cvodes.atol);
    d.cvodes.bdf = cv->choice("method", {"bdf", "adams"}, "bdf") == "bdf";
    d.cvodes.newton = cv->choice("iteration", {"newton", "fixed_point"}, "newton") == "newton";
    cv->reject_unknown_keys({"rtol", "atol", "method", "iteration"});
    file.validate([&] { d.cvodes.validate(); });
  }

  // How the residuals are read: plain least squares, or a Gaussian or Laplace likelihood,
  // in every experiment alike (the observables are the same states).
  if (auto noise = root.table("noise")) {
    const std::string kind = noise->choice("model", {"least_squares", "gaussian", "laplace"}, "least_squares");
    NoiseModel model_of_noise;
    if (kind != "least_squares") {
      model_of_noise.kind = kind == "gaussian" ? NoiseKind::kGaussian : NoiseKind::kLaplace;
      const std::string per = d.observation ? "observable" : "state";
      if (!noise->has("sigma"))
        throw InputError(path + ": [noise] model = \"" + kind + "\" needs sigma, one " +
                         (kind == "gaussian" ? "standard deviation" : "Laplace scale b") + " per " + per +
                         " (one estimated, sigma.<" + per + "> in [estimate] names, only needs its place)");
      model_of_noise.sigma = noise->numbers("sigma");
    } else if (noise->has("sigma")) {
      throw InputError(noise->where("sigma") +
                       ": only a noise model has a sigma (model = \"gaussian\" or \"laplace\")");
    }
    // How each state is compared: on its own scale or its logarithm's (any noise model).
    if (noise->has("transformation")) {
      const int ny = d.num_observables();
      const std::vector<std::string> words =
          noise->choices("transformation", {"lin", "log", "log10"}, std::vector<std::string>(ny, "lin"));
      if (static_cast<int>(words.size()) != ny)
        throw InputError(noise->where("transformation") + ": has " + std::to_string(words.size()) + " values; " +
                         (d.observation ? std::string("the spec has ") : "model '" + info.name + "' has ") +
                         std::to_string(ny) + (d.observation ? " observables" : " states"));
      for (const std::string& w : words)
        model_of_noise.transformation.push_back(w == "log"     ? Transformation::kLog
                                                : w == "log10" ? Transformation::kLog10
                                                               : Transformation::kLinear);
    }
    noise->reject_unknown_keys({"model", "sigma", "transformation"});
    for (Experiment& x : d.experiments) x.data.noise = model_of_noise;
  }
  for (const EstimatedParameter& e : d.estimated)
    if (e.is_noise_level() && !is_likelihood(d.noise_kind()))
      throw InputError(est->where("names") + ": '" + e.name +
                       "' estimates a noise level, which only a likelihood has: add [noise] model = \"gaussian\" "
                       "(or \"laplace\")");

  if (auto ms = root.table("multistart")) {
    c.starts = ms->integer_or("starts", c.starts);
    c.sampler = ms->choice("sampler", {"sobol", "lhs", "uniform"}, c.sampler);
    c.seed = static_cast<std::uint64_t>(ms->integer_or("seed", 1));
    c.cost_tolerance = ms->number_or("cost_tolerance", c.cost_tolerance);
    c.cost_floor = ms->number_or("cost_floor", c.cost_floor);
    c.distance_tolerance = ms->number_or("distance_tolerance", c.distance_tolerance);
    c.rank_tolerance = ms->number_or("rank_tolerance", c.rank_tolerance);
    c.refine_rtol = ms->number_or("refine_rtol", c.refine_rtol);
    ms->reject_unknown_keys({"starts", "sampler", "seed", "cost_tolerance", "cost_floor", "distance_tolerance",
                             "rank_tolerance", "refine_rtol"});
  }
  c.optimizer.cost_floor = 1e-20;
  if (auto solver = root.table("solver"))
    solver->reject_unknown_keys(read_solver_table(*solver, c.method, c.optimizer));
  root.reject_unknown_keys({"model", "description", "parameters", "observables", "observable_parameters", "problem",
                            "experiment", "estimate", "input", "cvodes", "integrator", "data", "noise", "multistart",
                            "solver"});
  // The options' ranges, located in the file here; the problem's, which need the data,
  // once they are loaded (io/data: load_data).
  file.validate([&] { c.validate(); });
  return s;
}

}  // namespace

}  // namespace attain::spec
