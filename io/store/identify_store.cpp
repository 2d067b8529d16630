#include "io/store/identify_store.hpp"

#include <cmath>
#include <limits>

#include "io/store/h5.hpp"

namespace attain::store {

namespace {

// The starts again in pyPESTO's result layout (pypesto.store.read_result reads
// /problem and /optimization/results/{id}), so that its waterfall and parameter
// plots load the file. x, x0, lb and ub are on the search scale θ (natural log
// for log-scale parameters), as pyPESTO keeps them on its optimiser's scale.
void write_pypesto_layout(H5::H5File& file, const spec::IdentifySpec& spec, const IdentificationProblem& problem,
                          const MultiStartOutcome& o) {
  const std::vector<double> lb = problem.theta_lower(), ub = problem.theta_upper();
  const auto q = static_cast<hsize_t>(lb.size());
  std::vector<std::string> names;
  for (const auto& e : spec.config.problem.estimated) names.push_back(e.name);

  H5::Group pr = file.createGroup("/problem");
  h5::write(pr, "lb", lb, {q});
  h5::write(pr, "ub", ub, {q});
  h5::write(pr, "lb_full", lb, {q});
  h5::write(pr, "ub_full", ub, {q});
  h5::write(pr, "x_names", names);
  h5::attribute(pr, "dim", static_cast<long long>(q));
  h5::attribute(pr, "dim_full", static_cast<long long>(q));

  file.createGroup("/optimization");
  H5::Group results = file.createGroup("/optimization/results");
  const std::string optimizer = "attain " + std::string(to_string(spec.config.method));
  for (const StartResult& s : o.starts) {
    H5::Group g = results.createGroup(std::to_string(s.id));
    const std::vector<double> x =
        s.alpha.size() == q ? problem.theta_from_alpha(s.alpha) : std::vector<double>(q, std::nan(""));
    h5::write(g, "x", x, {q});
    h5::write(g, "x0", problem.theta_from_alpha(s.alpha0), {q});
    h5::attribute(g, "id", std::to_string(s.id));
    h5::attribute(g, "fval", s.failed ? std::numeric_limits<double>::infinity() : s.cost);
    h5::attribute(g, "n_fval", static_cast<long long>(s.evaluations));
    h5::attribute(g, "exitflag", static_cast<long long>(s.failed ? -1 : static_cast<int>(s.reason)));
    h5::attribute(g, "time", s.wall_seconds);
    h5::attribute(g, "message", s.status);
    h5::attribute(g, "optimizer", optimizer);
  }
}

}  // namespace

void write_identify_file(const std::string& path, const spec::IdentifySpec& spec, const RunInfo& run,
                         const MultiStartOutcome& o) {
  H5::Exception::dontPrint();
  const IdentificationProblemData& d = spec.config.problem;
  const ModelInfo& info = d.model->info();
  const int n = info.num_states();
  const auto q = static_cast<hsize_t>(d.estimated.size());
  const auto S = static_cast<hsize_t>(o.starts.size());

  H5::H5File file(path, H5F_ACC_TRUNC);
  H5::Group root = file.openGroup("/");
  write_provenance(root, "identify", info, spec.text, spec.path, run);

  H5::Group g = file.createGroup("/identify");
  std::vector<std::string> pnames, pscales, status;
  std::vector<double> lower, upper;
  for (const auto& e : d.estimated) {
    pnames.push_back(e.name);
    pscales.push_back(e.scale == ParameterScale::kLog ? "log" : "linear");
    lower.push_back(e.lower);
    upper.push_back(e.upper);
  }
  std::vector<double> starts, estimates, cost, wall, cpu;
  std::vector<int> iterations, evaluations, optimum, id;
  for (const StartResult& s : o.starts) {
    id.push_back(s.id);
    starts.insert(starts.end(), s.alpha0.begin(), s.alpha0.end());
    if (s.alpha.size() == q) estimates.insert(estimates.end(), s.alpha.begin(), s.alpha.end());
    else estimates.insert(estimates.end(), q, std::nan(""));
    cost.push_back(s.cost);
    status.push_back(s.status);
    iterations.push_back(s.iterations);
    evaluations.push_back(s.evaluations);
    wall.push_back(s.wall_seconds);
    cpu.push_back(s.cpu_seconds);
  }
  for (int k : o.optimum) optimum.push_back(k);
  h5::write(g, "start_id", id, {S});
  h5::write(g, "starts", starts, {S, q}, true);
  h5::write(g, "estimates", estimates, {S, q}, true);
  h5::write(g, "cost", cost, {S});
  h5::write(g, "status", status);
  h5::write(g, "iterations", iterations, {S});
  h5::write(g, "evaluations", evaluations, {S});
  h5::write(g, "optimum", optimum, {S});
  h5::write(g, "wall_seconds", wall, {S});
  h5::write(g, "cpu_seconds", cpu, {S});
  h5::attribute(g, "parameter_names", pnames);
  h5::attribute(g, "parameter_scales", pscales);
  h5::attribute(g, "lower", lower);
  h5::attribute(g, "upper", upper);
  h5::attribute(g, "best_cost", o.best_cost);
  h5::attribute(g, "best_start", static_cast<long long>(o.best_start));
  h5::attribute(g, "starts_at_best", static_cast<long long>(o.starts_at_best));
  h5::attribute(g, "optima", static_cast<long long>(o.optima));
  h5::attribute(g, "rank", static_cast<long long>(o.identifiability.rank));
  h5::attribute(g, "summary", o.identifiability.summary);
  h5::attribute(g, "method", std::string(to_string(spec.config.method)));
  h5::attribute(g, "sampler", spec.config.sampler);
  h5::attribute(g, "seed", static_cast<long long>(spec.config.seed));
  h5::attribute(g, "data_source", spec.data_source);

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
  h5::attribute(id_group, "weakly_determined", r.weakly_determined);

  const IdentificationProblem problem(d);
  write_pypesto_layout(file, spec, problem, o);

  // The data as used, so that the study can be rerun from this file alone.
  H5::Group data = file.createGroup("/identify/data");
  const auto K = static_cast<hsize_t>(d.data.t.size());
  h5::write(data, "t", d.data.t, {K});
  h5::write(data, "y", d.data.y, {K, static_cast<hsize_t>(n)}, true);
  h5::attribute(data, "weights", d.data.weights);
  h5::attribute(data, "form", std::string(d.data.integral ? "integral" : "sum"));

  // The fitted trajectory at the best estimate, on a fine grid and at the data times.
  if (o.best_start >= 0) {
    const std::vector<double> p = problem.full_parameters(o.starts[o.best_start].alpha);
    std::vector<double> fine;
    const double t_end = d.data.t.back();
    for (int k = 0; k <= 400; ++k) fine.push_back(t_end * k / 400.0);
    try {
      const auto x_fine = synthesize_observations(d, p, fine, {}, 0);
      const auto x_data = synthesize_observations(d, p, d.data.t, {}, 0);
      H5::Group fit = file.createGroup("/identify/fit");
      h5::write(fit, "t", fine, {static_cast<hsize_t>(fine.size())});
      h5::write(fit, "x", x_fine, {static_cast<hsize_t>(fine.size()), static_cast<hsize_t>(n)});
      h5::write(fit, "x_at_data", x_data, {K, static_cast<hsize_t>(n)});
      h5::attribute(fit, "start", static_cast<long long>(o.best_start));
    } catch (const std::exception&) {
      // A best estimate that cannot be re-integrated leaves the fit out; the rest stands.
    }
  }
  // With groups still open, close() only lets go of the file and the writing
  // happens later, in destructors that cannot report a full disk: flush first,
  // so that a failure throws here, before the file is renamed into place.
  file.flush(H5F_SCOPE_GLOBAL);
  file.close();
}

}  // namespace attain::store
