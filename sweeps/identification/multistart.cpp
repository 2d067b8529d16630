#include "sweeps/identification/multistart.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/campaign/bytes.hpp"
#include "sweeps/campaign/round_executor.hpp"
#include "sweeps/identification/start_sampler.hpp"
#include "sweeps/identification/unit_box_objective.hpp"

namespace attain {

void MultiStartConfig::validate() const {
  if (starts < 1) throw InputError("multistart.starts", std::to_string(starts) + " must be at least 1");
  (void)parse_sampler_kind(sampler, "multistart.sampler");
  if (threads < 1) throw InputError("threads", std::to_string(threads) + " must be at least 1");
  const std::pair<double, const char*> tolerances[] = {{cost_tolerance, "multistart.cost_tolerance"},
                                                       {cost_floor, "multistart.cost_floor"},
                                                       {distance_tolerance, "multistart.distance_tolerance"},
                                                       {rank_tolerance, "multistart.rank_tolerance"}};
  for (const auto& [v, field] : tolerances)
    if (!(v >= 0.0) || !std::isfinite(v)) throw InputError(field, format_number(v) + " must be a non-negative number");
  if (!(refine_rtol == 0.0 || (refine_rtol >= 1e-15 && refine_rtol < 1.0)))
    throw InputError("multistart.refine_rtol",
                     format_number(refine_rtol) + " must be 0 (no refinement) or lie in [1e-15, 1)");
  optimizer.validate("solver");
  problem.cvodes.validate();
}

namespace {

// One start as a campaign task: a single part, the local solve from its point.
struct StartTask {
  int id = 0;
  std::vector<double> v0;  // in the unit box
};

class StartSolver {
 public:
  using Task = StartTask;
  using Part = StartResult;
  using Result = StartResult;
  using Scratch = std::unique_ptr<IdentificationWorkspace>;  // each thread owns its CVODES memory

  StartSolver(const IdentificationProblem& problem, const MultiStartConfig& config) : problem_(problem), c_(config) {}

  [[nodiscard]] int task_id(const StartTask& t) const { return t.id; }
  [[nodiscard]] std::string pack_task(const StartTask& t) const {
    campaign::ByteWriter w;
    w.i64(t.id);
    w.f64s(t.v0);
    return w.take();
  }
  static StartTask unpack_task(const std::string& bytes) {
    campaign::ByteReader r(bytes);
    StartTask t;
    t.id = static_cast<int>(r.i64());
    t.v0 = r.f64s();
    ATTAIN_ASSERT(r.done(), "a start message has bytes left over");
    return t;
  }
  [[nodiscard]] int parts(const StartTask&) const { return 1; }
  [[nodiscard]] Scratch make_scratch() const { return problem_.make_workspace(); }
  [[nodiscard]] bool settles(const StartResult&) const { return false; }
  [[nodiscard]] StartResult assemble(const StartTask&, std::vector<std::optional<StartResult>>& parts, Scratch&) const {
    return std::move(*parts.front());
  }
  void check_resumed(const StartTask& t, const StartResult& r) const {
    if (static_cast<int>(r.alpha0.size()) != problem_.num_parameters())
      throw InputError("cannot resume: stored start " + std::to_string(t.id) + " has " +
                       std::to_string(r.alpha0.size()) + " parameters, this spec estimates " +
                       std::to_string(problem_.num_parameters()));
  }

  [[nodiscard]] StartResult solve_part(const StartTask& t, int, Scratch& integrator) const {
    StartResult r;
    r.id = t.id;
    identification::UnitBoxObjective f(problem_, *integrator);
    const int q = problem_.num_parameters();
    {
      const double* theta = f.to_theta(t.v0.data());
      r.alpha0 = problem_.alpha_from_theta(std::vector<double>(theta, theta + q));
    }
    std::vector<double> v = t.v0;
    try {
      const OptimizerSummary s = f.minimize(c_.method, c_.optimizer, v);
      const double* theta = f.to_theta(v.data());
      r.alpha = problem_.alpha_from_theta(std::vector<double>(theta, theta + q));
      r.cost = s.cost;
      r.cost0 = f.first_cost();
      r.iterations = s.iterations;
      r.evaluations = s.evaluations();
      r.gradient_evaluations = s.gradient_evaluations;
      r.status = f.status_of(s);
      r.trace = f.trace_of(s);
      if (std::isfinite(s.cost) && !f.derivatives_at(v, r.gradient, r.hessian)) {
        r.gradient.clear();
        r.hessian.clear();
      }
    } catch (const InternalError&) {
      throw;  // a bug: not a task's numerical trouble
    } catch (const std::exception& e) {
      r.status = TaskStatus::failure(e.what());
    }
    return r;
  }

 private:
  const IdentificationProblem& problem_;
  const MultiStartConfig& c_;
};

}  // namespace

struct StartServer::State {
  explicit State(const MultiStartConfig& config)
      : c(config), problem(c.problem), solver(problem, c), campaign({c.threads, {}, nullptr, {}, nullptr, true}) {}
  MultiStartConfig c;
  IdentificationProblem problem;
  StartSolver solver;
  campaign::Campaign<StartResult> campaign;
};

StartServer::StartServer(const MultiStartConfig& config) : state_(std::make_unique<State>(config)) {}
StartServer::~StartServer() = default;

std::vector<StartResult> StartServer::solve(const std::vector<std::string>& packed) {
  std::vector<StartTask> tasks;
  for (const std::string& p : packed) tasks.push_back(StartSolver::unpack_task(p));
  return state_->campaign.run_round(state_->solver, tasks);
}

MultiStartOutcome run_multistart(const MultiStartConfig& c, const StartSink& sink,
                                 const std::vector<StartResult>* resume, const std::function<bool()>& stop,
                                 campaign::RemoteSolver<StartResult>* remote) {
  c.validate();
  const IdentificationProblem problem(c.problem);
  const int q = problem.num_parameters();
  const StartSampler sampler(parse_sampler_kind(c.sampler), q, c.starts, c.seed);

  if (resume != nullptr)
    for (const StartResult& r : *resume)
      if (r.id < 0 || r.id >= c.starts)
        throw InputError("cannot resume: stored start " + std::to_string(r.id) + " is not one of this spec's " +
                         std::to_string(c.starts) + " starts");
  std::vector<StartTask> tasks;
  for (int i = 0; i < c.starts; ++i) tasks.push_back({i, sampler.point(i)});
  campaign::Campaign<StartResult> campaign({c.threads, sink, resume, stop, remote});
  MultiStartOutcome out;
  out.starts = campaign.run_round(StartSolver(problem, c), tasks);

  // Optima: in the unit box, so that the distance tolerance means the same for every parameter.
  std::vector<double> costs;
  std::vector<std::vector<double>> scaled;
  const std::vector<double> lo = problem.theta_lower(), hi = problem.theta_upper();
  for (const StartResult& s : out.starts) {
    costs.push_back(s.status.failed() ? std::nan("") : s.cost);
    std::vector<double> v(q, 0.0);
    if (!s.status.failed()) {
      const std::vector<double> th = problem.theta_from_alpha(s.alpha);
      for (int j = 0; j < q; ++j) v[j] = hi[j] > lo[j] ? (th[j] - lo[j]) / (hi[j] - lo[j]) : 0.0;
    }
    scaled.push_back(std::move(v));
  }
  out.optimum = group_optima(costs, scaled, c.cost_tolerance, c.cost_floor, c.distance_tolerance);
  for (int i = 0; i < c.starts; ++i) {
    out.optima = std::max(out.optima, out.optimum[i] + 1);
    if (out.optimum[i] == 0) {
      ++out.starts_at_best;
      if (out.best_start < 0 || costs[i] < costs[out.best_start]) out.best_start = i;
    }
  }
  if (out.best_start < 0) return out;
  out.best_cost = out.starts[out.best_start].cost;

  // S at the best start, with respect to θ, for the rank and the null space.
  auto integrator = problem.make_workspace();
  const std::vector<double> theta = problem.theta_from_alpha(out.starts[out.best_start].alpha);
  const int R = problem.num_residuals();
  std::vector<double> r(R), S(static_cast<std::size_t>(R) * q);
  if (std::isfinite(problem.residuals(theta.data(), r.data(), S.data(), *integrator))) {
    Eigen::MatrixXd M(R, q);
    for (int i = 0; i < R; ++i)
      for (int j = 0; j < q; ++j) M(i, j) = S[static_cast<std::size_t>(i) * q + j];
    std::vector<std::string> names;
    for (const auto& e : problem.data().estimated) names.push_back(e.name);
    std::vector<std::vector<double>> best_estimates;
    for (int i = 0; i < c.starts; ++i)
      if (out.optimum[i] == 0) best_estimates.push_back(out.starts[i].alpha);
    out.identifiability = analyse_identifiability(M, names, best_estimates, c.rank_tolerance);
    // The design over the unknowns that act through x, then each experiment alone: its
    // rows, over the ones that act on it.
    if (problem.num_experiments() > 1) {
      std::vector<int> through_x;
      for (int j = 0; j < q; ++j)
        if (!problem.data().estimated[j].is_noise_level()) through_x.push_back(j);
      Eigen::MatrixXd Mx(R, static_cast<Eigen::Index>(through_x.size()));
      std::vector<std::string> names_x;
      for (std::size_t c2 = 0; c2 < through_x.size(); ++c2) {
        Mx.col(static_cast<Eigen::Index>(c2)) = M.col(through_x[c2]);
        names_x.push_back(names[through_x[c2]]);
      }
      out.design_rank = through_x.size() == static_cast<std::size_t>(q) ? out.identifiability.rank
                        : through_x.empty()                             ? 0
                                            : analyse_identifiability(Mx, names_x, {}, c.rank_tolerance).rank;
    }
    for (int e = 0; problem.num_experiments() > 1 && e < problem.num_experiments(); ++e) {
      std::vector<int> columns;
      for (int j = 0; j < q; ++j)
        if (problem.acts_on(j, e) && !problem.data().estimated[j].is_noise_level()) columns.push_back(j);
      const int rows = problem.residual_count(e), first = problem.first_residual(e);
      Eigen::MatrixXd Me(rows, static_cast<Eigen::Index>(columns.size()));
      std::vector<std::string> names_e;
      for (std::size_t c2 = 0; c2 < columns.size(); ++c2) {
        names_e.push_back(names[columns[c2]]);
        for (int i = 0; i < rows; ++i) Me(i, static_cast<Eigen::Index>(c2)) = M(first + i, columns[c2]);
      }
      // No spread: the starts fit the study, not this experiment alone.
      out.experiment_identifiability.push_back(
          columns.empty() ? IdentifiabilityReport{} : analyse_identifiability(Me, names_e, {}, c.rank_tolerance));
      out.experiment_columns.push_back(std::move(columns));
    }
  }
  return out;
}

IdentificationFit compute_fit(const IdentificationProblemData& d, const MultiStartOutcome& o) {
  IdentificationFit fit;
  if (o.best_start < 0) return fit;
  const IdentificationProblem problem(d);
  const std::vector<double>& alpha = o.starts[o.best_start].alpha;
  try {
    for (int e = 0; e < problem.num_experiments(); ++e) {
      Experiment x = problem.data().experiments[e];
      x.x0 = problem.initial_state(alpha, e);
      const std::vector<double> p = problem.full_parameters(alpha, e);
      const std::vector<double> q = problem.observation_parameters(alpha, e);
      ExperimentFit f;
      const double t_end = x.data.t.back();
      for (int k = 0; k <= 400; ++k) f.t.push_back(t_end * k / 400.0);
      const int n = d.model->num_states();
      f.x = simulate_states(d.model, d.cvodes, x, p, f.t);
      f.x_at_data = simulate_states(d.model, d.cvodes, x, p, x.data.t);
      f.y = observe(d.observation.get(), f.t, f.x, n, p, q);
      f.y_at_data = observe(d.observation.get(), x.data.t, f.x_at_data, n, p, q);
      fit.experiments.push_back(std::move(f));
    }
    fit.start = o.best_start;
  } catch (const std::exception&) {
    // A best estimate that cannot be re-integrated has no fit; the rest of the results stand.
    fit = IdentificationFit{};
  }
  return fit;
}

SearchScaleView search_scale_view(const IdentificationProblemData& d, const MultiStartOutcome& o) {
  const IdentificationProblem problem(d);
  SearchScaleView v;
  v.lower = problem.theta_lower();
  v.upper = problem.theta_upper();
  const std::size_t q = v.lower.size();
  for (const StartResult& s : o.starts) {
    v.x0.push_back(problem.theta_from_alpha(s.alpha0));
    v.x.push_back(s.alpha.size() == q ? problem.theta_from_alpha(s.alpha) : std::vector<double>(q, std::nan("")));
  }
  return v;
}

}  // namespace attain
