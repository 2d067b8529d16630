#include "io/store/kinds/identify.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/store/enumerations.hpp"
#include "io/store/h5.hpp"
#include "io/store/seal.hpp"
#include "io/store/result_rows.hpp"
#include "io/store/table_io.hpp"

namespace attain::store {

int pypesto_exitflag(const TaskStatus& s) {
  if (s.failed()) return -1;
  if (s.kind == TaskKind::kOk) return 0;
  return s.reason == StopReason::kIterationLimit || s.reason == StopReason::kEvaluationLimit ? 1 : 2;
}

namespace {

// The starts' traces as pyPESTO 0.6.0's Hdf5History (pypesto/history/hdf5.py) keeps
// an optimizer's history: /history/<id>/trace/<k>/{x, fval, time} per iterate k
// (x on the search scale θ, fval as /optimization's, time the thread time since
// the start began, pyPESTO's seconds since it did), the counters as attributes of
// /history/<id>/trace and the stop under /history/<id>/messages. pyPESTO's reader
// loads it as each start's history, so pypesto.visualize.optimizer_history draws
// the traces. Only accepted iterates are in it (pyPESTO's has every evaluation),
// and no gradient per iterate (attain keeps only its projected norm). A group per
// iterate costs about 1.7 kB (the robot's 1000 starts: 18 MB more than the file's
// own 4 MB), so it is written on request (`attain identify --pypesto-history`).
void write_pypesto_history(H5::H5File& file, const MultiStartConfig& config, const MultiStartOutcome& o,
                           double cost_offset) {
  const auto& est = config.problem.estimated;
  const std::size_t q = est.size(), w = TaskTrace::kFields.size() + q;
  const bool least_squares = config.method == OptimizerMethod::kProjectedLm;
  H5::Group history = file.createGroup("/history");
  auto theta = [&](const double* alpha) {
    std::vector<double> x(q);
    for (std::size_t j = 0; j < q; ++j) x[j] = est[j].scale == ParameterScale::kLog ? std::log(alpha[j]) : alpha[j];
    return x;
  };
  for (const StartResult& s : o.starts) {
    const TaskTrace& t = s.trace;
    H5::Group h = history.createGroup(std::to_string(s.id));
    H5::Group tr = h.createGroup("trace");
    const bool traced = t.parameters == static_cast<int>(q) && !t.empty();
    const std::size_t n = traced ? t.entries() : 1;
    for (std::size_t k = 0; k < n; ++k) {
      H5::Group it = tr.createGroup(std::to_string(k));
      if (traced) {
        h5::write(it, "x", theta(t.values.data() + k * w + TaskTrace::kFields.size()), {q});
        h5::write(it, "fval", std::vector<double>{t.at(k, TaskTrace::kCost) + cost_offset}, {});
        h5::write(it, "time", std::vector<double>{t.at(k, TaskTrace::kThreadSeconds)}, {});
      } else {
        // Failed at its first evaluation: pyPESTO's history holds that one, at x0, fval = inf.
        h5::write(it, "x", theta(s.alpha0.data()), {q});
        h5::write(it, "fval", std::vector<double>{std::numeric_limits<double>::infinity()}, {});
        h5::write(it, "time", std::vector<double>{0.0}, {});
      }
    }
    h5::attribute(tr, "n_iterations", static_cast<long long>(n));
    h5::attribute(tr, "n_fval", static_cast<long long>(s.evaluations));
    h5::attribute(tr, "n_grad", static_cast<long long>(s.gradient_evaluations));
    h5::attribute(tr, "n_hess", 0LL);
    h5::attribute(tr, "n_res", static_cast<long long>(least_squares ? s.evaluations : 0));
    h5::attribute(tr, "n_sres", static_cast<long long>(least_squares ? s.gradient_evaluations : 0));
    h5::attribute(tr, "start_time", 0.0);
    h5::attribute(tr, "trace_save_iter", 1LL);
    H5::Group m = h.createGroup("messages");
    h5::attribute(m, "message", s.status.text());
    h5::attribute(m, "exitflag", std::to_string(pypesto_exitflag(s.status)));
  }
}

// The starts again in pyPESTO's result layout, as pyPESTO 0.6.0's own writers
// (pypesto/store/save_to_hdf5.py: ProblemHDF5Writer, OptimizationResultHDF5Writer)
// write it, so that pypesto.store.read_result loads the file and pyPESTO's plots
// draw from it (tests/system/pypesto_reader_test.py runs pyPESTO's reader). pyPESTO's
// reader sets every dataset and attribute under /problem on a Problem, so only its
// plain attributes may be there (not `lb`, `ub` or `dim`: read-only properties).
// x, x0, grad, hess, lb and ub are on the search scale θ (ln α for a log-scale
// parameter: pyPESTO's "log"), the scale pyPESTO keeps x on.
void write_pypesto_layout(H5::H5File& file, const MultiStartConfig& config, const SearchScaleView& v,
                          const MultiStartOutcome& o, double cost_offset, bool pypesto_history) {
  const auto q = static_cast<hsize_t>(v.lower.size());
  std::vector<std::string> names, scales;
  for (const auto& e : config.problem.estimated) {
    names.push_back(e.name);
    scales.push_back(e.scale == ParameterScale::kLog ? "log" : "lin");
  }
  H5::Group pr = file.createGroup("/problem");
  h5::write(pr, "lb_full", v.lower, {q});
  h5::write(pr, "ub_full", v.upper, {q});
  h5::write(pr, "lb_init_full", v.lower, {q});  // the starts are sampled in the bounds
  h5::write(pr, "ub_init_full", v.upper, {q});
  h5::write(pr, "x_names", names);
  h5::write(pr, "x_scales", scales);
  h5::write_scalar(pr, "config",
                   "{'type': 'attain', 'model': '" + config.problem.model->name() + "', 'method': '" +
                       std::string(to_string(config.method)) + "'}");
  h5::attribute(pr, "dim_full", static_cast<long long>(q));

  file.createGroup("/optimization");
  H5::Group results = file.createGroup("/optimization/results");
  const std::string optimizer = "attain " + std::string(to_string(config.method));
  const bool least_squares = config.method == OptimizerMethod::kProjectedLm;
  std::vector<int> free_indices(q);
  for (hsize_t j = 0; j < q; ++j) free_indices[j] = static_cast<int>(j);
  for (std::size_t k = 0; k < o.starts.size(); ++k) {
    const StartResult& s = o.starts[k];
    const bool failed = s.status.failed();
    H5::Group g = results.createGroup(std::to_string(s.id));
    // A failed start as pyPESTO keeps one: x0, no x, fval = inf, exitflag = -1.
    if (!failed) h5::write(g, "x", v.x[k], {q});
    h5::write(g, "x0", v.x0[k], {q});
    h5::write(g, "free_indices", free_indices, {q});
    if (!failed && s.gradient.size() == q) h5::write(g, "grad", s.gradient, {q});
    if (!failed && s.hessian.size() == q * q) h5::write(g, "hess", s.hessian, {q, q});
    h5::attribute(g, "id", std::to_string(s.id));
    // fval: −ln L with Gaussian noise (J + c), J itself for least squares.
    h5::attribute(g, "fval", failed ? std::numeric_limits<double>::infinity() : s.cost + cost_offset);
    if (std::isfinite(s.cost0)) h5::attribute(g, "fval0", s.cost0 + cost_offset);
    h5::attribute(g, "n_fval", static_cast<long long>(s.evaluations));
    h5::attribute(g, "n_grad", static_cast<long long>(s.gradient_evaluations));
    h5::attribute(g, "n_hess", 0LL);
    h5::attribute(g, "n_res", static_cast<long long>(least_squares ? s.evaluations : 0));
    h5::attribute(g, "n_sres", static_cast<long long>(least_squares ? s.gradient_evaluations : 0));
    h5::attribute(g, "exitflag", static_cast<long long>(pypesto_exitflag(s.status)));
    h5::attribute(g, "time", s.wall_seconds);
    h5::attribute(g, "message", s.status.text());
    h5::attribute(g, "optimizer", optimizer);
  }
  if (pypesto_history) write_pypesto_history(file, config, o, cost_offset);
}

}  // namespace

const AttributeSchema<IdentifyAttributes>& identify_attributes_schema() {
  using A = IdentifyAttributes;
  static const AttributeSchema<A> schema = {
      attr<A>("parameter_names", "the estimated parameters, in the order of the estimates' columns",
              &A::parameter_names),
      attr<A>("parameter_scales", "each one's search scale: linear or log", &A::parameter_scales),
      attr<A>("lower", "their lower bounds (the parameters' own units)", &A::lower),
      attr<A>("upper", "their upper bounds", &A::upper),
      attr<A>("best_cost", "the least J over the starts", &A::best_cost),
      attr<A>("best_start", "the start that reached it (-1: every start failed)", &A::best_start),
      attr<A>("starts_at_best", "starts within the 'equally good' tolerance of the best cost", &A::starts_at_best),
      attr<A>("optima", "distinct optima among the starts", &A::optima),
      attr<A>("rank", "the rank of S = dr/dtheta at the best start", &A::rank),
      attr<A>("summary", "the identifiability in words", &A::summary),
      attr<A>("method", "the local method: lm, lbfgs or cg", &A::method),
      attr<A>("integrator", "dopri5, cvodes_bdf or cvodes_adams, as resolved for the model", &A::integrator),
      attr<A>("integrator_code", "the same as a code (/enumerations/integrator)", &A::integrator_code),
      attr<A>("integrator_rtol", "its relative tolerance", &A::integrator_rtol),
      attr<A>("integrator_atol", "its absolute tolerance", &A::integrator_atol),
      attr<A>("trace", "on: every start's iterations are kept (trace, trace_offsets)", &A::trace),
      attr<A>("sampler", "how the starts were drawn: sobol, lhs or uniform", &A::sampler),
      Attribute<A>{"seed", AttributeType::kInt, "the starts' seed (a start's point depends on it and its index only)",
                   [](const A& a) { return AttributeValue(static_cast<long long>(a.seed)); },
                   [](A& a, const AttributeValue& v) { a.seed = static_cast<std::uint64_t>(std::get<long long>(v)); }},
      attr<A>("data_source", "where the data came from (a file, or synthesised)", &A::data_source),
      attr<A>("noise_model", "gaussian or laplace (cost + cost_offset = -ln L), or least_squares", &A::noise_model),
      attr<A>("objective", "what the cost is, in words", &A::objective),
      when(attr<A>("noise_sigma",
                   "per state: the noise's scale, its standard deviation (gaussian) or Laplace scale b (laplace); "
                   "an estimated one's is its estimate's place only",
                   &A::noise_sigma),
           [](const A& a) { return a.noise_model == "gaussian" || a.noise_model == "laplace"; }),
      attr<A>("cost_offset", "-ln L = cost + cost_offset (0 for least squares)", &A::cost_offset),
  };
  return schema;
}

namespace {

const AttributeSchema<IdentifiabilityReport>& identifiability_schema() {
  using R = IdentifiabilityReport;
  static const AttributeSchema<R> schema = {
      attr<R>("weakly_determined",
              "parameters the rank calls determined that still vary by more than 1 % across the best optimum's starts",
              &R::weakly_determined),
  };
  return schema;
}

struct DataAttributes {
  std::vector<double> weights;
  std::string form;
  std::vector<std::string> observables, formulas;  // with [observables] only
};
const AttributeSchema<DataAttributes>& data_schema() {
  using D = DataAttributes;
  const auto observed = [](const D& d) { return !d.observables.empty(); };
  const auto only_observed = [observed](Attribute<D> a) {
    a.present = observed;
    return a;
  };
  static const AttributeSchema<D> schema = {
      attr<D>("weights", "per observable (a state, without [observables]): the weights W of the residuals",
              &D::weights),
      attr<D>("form", "sum (over the samples) or integral (trapezoidal, over time)", &D::form),
      only_observed(attr<D>("observables",
                            "the columns of y: the spec's [observables] (written only with them; without, the "
                            "model's states)",
                            &D::observables)),
      only_observed(attr<D>("formulas", "each observable's h(t, x, p, q) as the spec writes it", &D::formulas)),
  };
  return schema;
}

const AttributeSchema<IdentificationFit>& fit_schema() {
  using F = IdentificationFit;
  static const AttributeSchema<F> schema = {
      attr<F>("start", "the start whose estimate the fitted trajectory is of", &F::start),
  };
  return schema;
}

// /identify/experiments of a study: its experiments in order, each a group by its name.
struct ExperimentsAttributes {
  std::vector<std::string> names;
  int design_rank = -1;
};
const AttributeSchema<ExperimentsAttributes>& experiments_schema() {
  using E = ExperimentsAttributes;
  static const AttributeSchema<E> schema = {
      attr<E>("names", "the study's experiments in order, each a group of this name", &E::names),
      attr<E>("design_rank",
              "the study's rank over the unknowns that act through x (its noise levels left out), which the "
              "experiments' ranks compare with",
              &E::design_rank),
  };
  return schema;
}

// /identify/experiments/<name>/identifiability: what the experiment alone determines.
using ExperimentIdentifiability = IdentifyFile::ExperimentIdentifiability;
const AttributeSchema<ExperimentIdentifiability>& experiment_identifiability_schema() {
  using X = ExperimentIdentifiability;
  static const AttributeSchema<X> schema = {
      attr<X>("parameter_names", "the estimated parameters that act on this experiment (the columns of its S)",
              &X::parameter_names),
      attr<X>("rank", "the rank of this experiment's S alone at the study's best start", &X::rank),
      attr<X>("summary", "what this experiment alone determines, in words", &X::summary),
  };
  return schema;
}

// An experiment's data as used (t, y, the weights and form) into `parent`/data.
void write_data_group(H5::Group& parent, const Observations& o, const IdentificationProblemData& d) {
  H5::Group data = parent.createGroup("data");
  const auto K = static_cast<hsize_t>(o.t.size());
  const int ny = d.num_observables();
  h5::write(data, "t", o.t, {K});
  h5::write(data, "y", o.y, {K, static_cast<hsize_t>(ny)}, true, 4096);  // read whole: not a chunk per sample
  DataAttributes a{o.weights, o.integral ? "integral" : "sum", {}, {}};
  if (d.observation) {
    for (const NamedQuantity& y : d.observables()) {
      a.observables.push_back(y.name);
      a.formulas.push_back(y.description);  // the spec's expression
    }
  }
  write_attributes(data, data_schema(), a);
}

// An experiment's fitted trajectory at the best estimate into `parent`/fit.
void write_fit_group(H5::Group& parent, const IdentificationFit& fit, const ExperimentFit& f, std::size_t K, int n,
                     const IdentificationProblemData& d) {
  H5::Group g = parent.createGroup("fit");
  h5::write(g, "t", f.t, {static_cast<hsize_t>(f.t.size())});
  h5::write(g, "x", f.x, {static_cast<hsize_t>(f.t.size()), static_cast<hsize_t>(n)});
  h5::write(g, "x_at_data", f.x_at_data, {static_cast<hsize_t>(K), static_cast<hsize_t>(n)});
  if (d.observation) {
    // The observables h at the estimate: what the data are compared with.
    const auto ny = static_cast<hsize_t>(d.num_observables());
    h5::write(g, "y", f.y, {static_cast<hsize_t>(f.t.size()), ny});
    h5::write(g, "y_at_data", f.y_at_data, {static_cast<hsize_t>(K), ny});
  }
  write_attributes(g, fit_schema(), fit);
}

}  // namespace

const AttributeSchema<RefinedAttributes>& refined_attributes_schema() {
  using R = RefinedAttributes;
  static const AttributeSchema<R> schema = {
      attr<R>("solved", "1: the best estimate was re-solved (estimates holds the result), 0: not (status says why)",
              &R::solved),
      attr<R>("status", "the solve's status, or why it was not solved", &R::status),
      attr<R>("rtol", "the integrator's relative tolerance it was solved at", &R::rtol),
      attr<R>("atol", "its absolute tolerance (the fit's, scaled as rtol is)", &R::atol),
      attr<R>("cost", "J at the refined estimate, at that tolerance", &R::cost),
      attr<R>("cost_before", "J at the multistart's best estimate, at that tolerance", &R::cost_before),
      attr<R>("largest_relative_change", "max over the parameters of |refined - best| / |best|",
              &R::largest_relative_change),
      attr<R>("iterations", "the local solve's iterations", &R::iterations),
  };
  return schema;
}

RefinedAttributes refined_attributes(const RefinedEstimate& refined) {
  RefinedAttributes a;
  a.solved = refined.solved ? 1 : 0;
  a.status = refined.skipped.empty() ? refined.status.text() : "skipped: " + refined.skipped;
  a.rtol = refined.rtol;
  a.atol = refined.atol;
  a.cost = refined.cost;
  a.cost_before = refined.cost_before;
  a.largest_relative_change = refined.largest_relative_change;
  a.iterations = refined.iterations;
  return a;
}

IdentifyFile read_identify_file(const H5::H5File& f) {
  IdentifyFile id;
  id.provenance = read_provenance(f, "identify", "/identify", "an identification's", "`attain identify SPEC -o FILE`");
  const H5::Group g = f.openGroup("/identify");
  read_attributes(g, identify_attributes_schema(), id.identify);
  // The integrator by its code, named by the file (the word alone in older files).
  const std::vector<std::string> integrators = read_enumeration(f, "integrator");
  const int code = id.identify.integrator_code;
  if (code >= 0 && code < static_cast<int>(integrators.size())) id.identify.integrator = integrators[code];
  id.starts = read_table(g, start_result_schema(static_cast<int>(id.identify.parameter_names.size())));
  if (g.nameExists("identifiability"))
    id.singular_values = h5::read_doubles(g.openGroup("identifiability"), "singular_values");
  const auto read_observables = [&id](const H5::Group& data) {
    if (!id.observables.empty()) return;
    DataAttributes a;
    read_attributes(data, data_schema(), a);
    id.observables = a.observables;
    id.formulas = a.formulas;
  };
  if (g.nameExists("data") && g.openGroup("data").nameExists("t")) {
    const H5::Group data = f.openGroup("/identify/data");
    id.data.push_back({"", h5::read_doubles(data, "t"), h5::read_doubles(data, "y")});
    read_observables(data);
  } else if (g.nameExists("experiments")) {
    const H5::Group all = g.openGroup("experiments");
    ExperimentsAttributes order;
    read_attributes(all, experiments_schema(), order);
    id.design_rank = order.design_rank;
    for (const std::string& name : order.names) {
      const H5::Group experiment = all.openGroup(name);
      const H5::Group data = experiment.openGroup("data");
      id.data.push_back({name, h5::read_doubles(data, "t"), h5::read_doubles(data, "y")});
      read_observables(data);
      if (experiment.nameExists("identifiability")) {
        ExperimentIdentifiability x;
        read_attributes(experiment.openGroup("identifiability"), experiment_identifiability_schema(), x);
        x.name = name;
        id.experiments.push_back(std::move(x));
      }
    }
  }
  if (g.nameExists("refined")) {
    const H5::Group r = g.openGroup("refined");
    id.has_refined = true;
    read_attributes(r, refined_attributes_schema(), id.refined);
    if (r.nameExists("estimates")) id.refined_estimates = h5::read_doubles(r, "estimates");
  }
  return id;
}

void write_identify_file(const std::string& path, const MultiStartConfig& config, const SpecCopy& spec,
                         const std::string& data_source, const RunInfo& run, const MultiStartOutcome& o,
                         const IdentificationFit& fit, const RefinedEstimate& refined,
                         const SearchScaleView& search_scale, bool pypesto_history) {
  H5::Exception::dontPrint();
  const IdentificationProblemData& d = config.problem;
  const ModelInfo& info = d.model->info();
  const int n = info.num_states();
  const auto q = static_cast<hsize_t>(d.estimated.size());
  const auto S = static_cast<hsize_t>(o.starts.size());

  const auto schema = start_result_schema(static_cast<int>(q));
  // The table, and as much again for pyPESTO's layout (a group per start) and its history.
  H5::H5File file = create_results_file(path, 2 * raw_bytes(schema, o.starts) + (std::uintmax_t{1} << 20));
  H5::Group root = file.openGroup("/");
  write_provenance(root, "identify", info, spec.text, spec.path, run);

  H5::Group g = file.createGroup("/identify");
  IdentifyAttributes a;
  for (const auto& e : d.estimated) {
    a.parameter_names.push_back(e.name);
    a.parameter_scales.push_back(e.scale == ParameterScale::kLog ? "log" : "linear");
    a.lower.push_back(e.lower);
    a.upper.push_back(e.upper);
  }
  a.best_cost = o.best_cost;
  a.best_start = o.best_start;
  a.starts_at_best = o.starts_at_best;
  a.optima = o.optima;
  a.rank = o.identifiability.rank;
  a.summary = o.identifiability.summary;
  a.method = std::string(to_string(config.method));
  // The integrator as resolved (a spec may leave it to the model): what a profile
  // of this file integrates with.
  a.integrator = integrator_name(d.cvodes);
  a.integrator_code = static_cast<int>(integrator_method(d.cvodes));
  a.integrator_rtol = d.cvodes.rtol;
  a.integrator_atol = d.cvodes.atol;
  a.trace = trace_setting(config.optimizer.record_trace).second;
  a.sampler = config.sampler;
  a.seed = config.seed;
  a.data_source = data_source;
  write_table(g, schema, o.starts,
              {{"optimum", "int", 1, "the optimum the start belongs to: 0 = the best, -1 = failed"}});
  h5::write(g, "optimum", o.optimum, {S});
  write_stop_reasons(file);
  write_enumeration(file, "integrator", integrator_names(),
                    "the identification's integrators, by code: the value of /identify's integrator_code");
  H5::Group id_group = file.createGroup("/identify/identifiability");
  const IdentifiabilityReport& r = o.identifiability;
  h5::write(id_group, "singular_values", r.singular_values, {static_cast<hsize_t>(r.singular_values.size())});
  auto write_matrix = [&](const char* name, const Eigen::MatrixXd& M) {
    std::vector<double> v(static_cast<std::size_t>(M.rows() * M.cols()));
    for (Eigen::Index i = 0; i < M.rows(); ++i)
      for (Eigen::Index j = 0; j < M.cols(); ++j) v[i * M.cols() + j] = M(i, j);
    h5::write(id_group, name, v, {static_cast<hsize_t>(M.rows()), static_cast<hsize_t>(M.cols())});
  };
  write_matrix("null_space", r.null_space);
  write_matrix("identifiable", r.identifiable);
  h5::write(id_group, "spread", r.spread, {static_cast<hsize_t>(r.spread.size())});
  write_attributes(id_group, identifiability_schema(), r);

  const IdentificationProblem problem(d);
  const bool gaussian = is_likelihood(d.noise_kind());
  a.noise_model = to_string(d.noise_kind());
  const bool sigma_estimated = std::any_of(d.estimated.begin(), d.estimated.end(),
                                           [](const EstimatedParameter& e) { return e.is_noise_level(); });
  a.objective = gaussian ? std::string("negative log-likelihood -ln L = cost + cost_offset (") +
                               (d.noise_kind() == NoiseKind::kLaplace ? "Laplace noise, r = sqrt(2|e|/b), b "
                                                                      : "Gaussian noise, sigma ") +
                               (sigma_estimated ? "estimated: cost holds its ln sigma terms)" : "given)")
                : d.observation ? "least squares: cost = 1/2 sum_k w_k |W (h(t_k, x(t_k), p, q) - y_k)|^2"
                                : "least squares: cost = 1/2 sum_k w_k |W (x(t_k) - y_k)|^2";
  if (gaussian) a.noise_sigma = d.experiments.front().data.noise.sigma;
  a.cost_offset = problem.cost_offset();
  write_attributes(g, identify_attributes_schema(), a);
  write_pypesto_layout(file, config, search_scale, o, problem.cost_offset(), pypesto_history);

  // The data as used, so that the study can be rerun from this file alone, and the
  // fitted trajectory at the best estimate, on a fine grid and at the data times: where
  // a one-experiment file has always kept them, or per experiment of a study.
  const bool fitted = fit.start >= 0 && fit.experiments.size() == d.experiments.size();
  if (d.experiments.size() == 1) {
    H5::Group identify = file.openGroup("/identify");
    write_data_group(identify, d.experiments[0].data, d);
    if (fitted) write_fit_group(identify, fit, fit.experiments[0], d.experiments[0].data.t.size(), n, d);
  } else {
    H5::Group all = file.createGroup("/identify/experiments");
    ExperimentsAttributes order;
    order.design_rank = o.design_rank;
    for (std::size_t e = 0; e < d.experiments.size(); ++e) {
      const Experiment& x = d.experiments[e];
      order.names.push_back(x.name);
      H5::Group eg = all.createGroup(x.name);
      h5::write(eg, "x0", x.x0, {static_cast<hsize_t>(n)});
      write_data_group(eg, x.data, d);
      if (fitted) write_fit_group(eg, fit, fit.experiments[e], x.data.t.size(), n, d);
      if (e < o.experiment_identifiability.size()) {
        const IdentifiabilityReport& re = o.experiment_identifiability[e];
        H5::Group ig = eg.createGroup("identifiability");
        h5::write(ig, "singular_values", re.singular_values, {static_cast<hsize_t>(re.singular_values.size())});
        ExperimentIdentifiability xa;
        xa.name = x.name;
        for (int j : o.experiment_columns[e]) xa.parameter_names.push_back(d.estimated[j].name);
        xa.rank = re.rank;
        xa.summary = re.summary;
        write_attributes(ig, experiment_identifiability_schema(), xa);
      }
    }
    write_attributes(all, experiments_schema(), order);
  }
  // The best estimate re-solved at a tight tolerance, beside the multistart's.
  {
    H5::Group r = file.createGroup("/identify/refined");
    if (refined.solved) h5::write(r, "estimates", refined.alpha, {q});
    write_attributes(r, refined_attributes_schema(), refined_attributes(refined));
  }
  // Flushed, then closed for real with the groups still open (create_results_file
  // closes strongly): a full disk throws here, before the file is renamed into place.
  file.flush(H5F_SCOPE_GLOBAL);
  file.close();
}

IdentifyFile read_identify_file(const std::string& path, bool ignore_checksum) {
  return read_results(path, ignore_checksum, [](const H5::H5File& f) { return read_identify_file(f); });
}

}  // namespace attain::store
