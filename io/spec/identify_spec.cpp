#include "io/spec/identify_spec.hpp"

#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "io/spec/spec_common.hpp"
#include "io/spec/toml_reader.hpp"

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
  const int n = info.num_states(), m = info.num_controls();
  const std::string of_model = "model '" + info.name + "'";
  MultiStartConfig& c = s.config;
  IdentificationProblemData& d = c.problem;
  d.model = model;
  d.parameters = header.parameters;

  auto problem = root.table("problem");
  if (!problem) throw InputError(path + ": the spec has no [problem] table (x0)");
  d.x0 = problem->numbers("x0");  // its length is the problem's to check
  problem->reject_unknown_keys({"x0"});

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
  // Bounds, scales and repeated names are the problem's to check (IdentificationProblem, below).
  for (std::size_t j = 0; j < names.size(); ++j) {
    const int idx = info.parameter_index(names[j]);
    if (idx < 0) {
      std::string known;
      for (const auto& q : info.parameters) known += (known.empty() ? "" : ", ") + q.name;
      throw InputError(est->where("names") + ": " + of_model + " has no parameter '" + names[j] +
                       "' (its parameters: " + known + ")");
    }
    d.estimated.push_back(
        {names[j], idx, lower[j], upper[j], scales[j] == "log" ? ParameterScale::kLog : ParameterScale::kLinear});
  }
  est->reject_unknown_keys({"names", "lower", "upper", "scale"});

  // The known input u(t).
  auto input = root.table("input");
  if (m == 0) {
    d.input = InputSignal::constant({});
  } else {
    if (!input) throw InputError(path + ": the spec has no [input] table (the known u(t))");
    const std::string kind = input->choice("kind", {"constant", "piecewise_constant", "sines"}, "piecewise_constant");
    try {
      if (kind == "constant") {
        d.input = InputSignal::constant(input->numbers("value"));
        input->reject_unknown_keys({"kind", "value"});
      } else if (kind == "piecewise_constant") {
        const std::vector<double> times = input->numbers("times");
        const std::vector<double> flat = input->numbers("values");
        d.input = InputSignal::piecewise_constant(times, flat, m);
        input->reject_unknown_keys({"kind", "times", "values"});
      } else if (kind == "sines") {
        d.input = InputSignal::sines(input->numbers("offset"), input->numbers("amplitude"), input->numbers("frequency"),
                                     input->numbers("phase"));
        input->reject_unknown_keys({"kind", "offset", "amplitude", "frequency", "phase"});
      }
    } catch (const InputError& e) {
      // Located already ("spec.toml:12: [input] …") or not: the file and table once.
      const std::string what = e.what();
      throw InputError(what.rfind(path, 0) == 0 ? what : path + ": [input] " + what);
    }
    if (d.input.num_controls() != m)
      throw InputError(path + ": [input] gives " + std::to_string(d.input.num_controls()) + " controls; " + of_model +
                       " has " + std::to_string(m));
  }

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

  // The data: a file, or synthesized from true parameters; where they are, here, and
  // loaded after reading (io/data: load_data).
  auto data = root.table("data");
  if (!data) throw InputError(path + ": the spec has no [data] table (file = … or synthesize = true)");
  const std::string file_name = data->string_or("file", "");
  DataSource& source = s.data;
  if (!file_name.empty()) {
    // Relative to the spec's folder, so a study moves as one folder.
    std::string full = file_name;
    const auto slash = path.find_last_of('/');
    if (file_name.front() != '/' && slash != std::string::npos) full = path.substr(0, slash + 1) + file_name;
    source.file = full;
    source.dataset = data->string_or("dataset", "");
    s.data_source = source.dataset.empty() ? full : full + ":" + source.dataset;
    s.data_path = full;
  } else {
    source.true_parameters = d.parameters;
    if (auto t = data->table("true_parameters")) read_parameter_overrides(*t, info, source.true_parameters);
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
      throw InputError(data->where("noise") + ": one standard deviation per state (" + std::to_string(n) + ")");
    const int seed = data->integer_or("seed", 1);
    source.seed = static_cast<std::uint64_t>(seed);
    for (int k = 1; k <= samples; ++k) d.data.t.push_back(t_end * k / samples);
    s.data_source = source.noise.empty()
                        ? std::string("synthesized from the true parameters, noise-free")
                        : "synthesized from the true parameters, Gaussian noise (seed " + std::to_string(seed) + ")";
    s.write_data = data->string_or("write", "");
  }
  d.data.weights = data->numbers_or("weights", std::vector<double>(n, 1.0));
  d.data.integral = data->choice("form", {"sum", "integral"}, "sum") == "integral";
  data->reject_unknown_keys(
      {"file", "dataset", "true_parameters", "t_end", "samples", "noise", "seed", "write", "weights", "form"});

  // How the residuals are read: plain least squares, or a Gaussian likelihood.
  if (auto noise = root.table("noise")) {
    const std::string kind = noise->choice("model", {"least_squares", "gaussian"}, "least_squares");
    if (kind == "gaussian") {
      d.data.noise.kind = NoiseKind::kGaussian;
      if (!noise->has("sigma"))
        throw InputError(path + ": [noise] model = \"gaussian\" needs sigma, one standard deviation per state");
      d.data.noise.sigma = noise->numbers("sigma");
    } else if (noise->has("sigma")) {
      throw InputError(noise->where("sigma") + ": only a Gaussian noise model has a sigma (model = \"gaussian\")");
    }
    noise->reject_unknown_keys({"model", "sigma"});
  }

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
  root.reject_unknown_keys({"model", "description", "parameters", "problem", "estimate", "input", "cvodes",
                            "integrator", "data", "noise", "multistart", "solver"});
  // The options' ranges, located in the file here; the problem's, which need the data,
  // once they are loaded (io/data: load_data).
  file.validate([&] { c.validate(); });
  return s;
}

}  // namespace

}  // namespace attain::spec
