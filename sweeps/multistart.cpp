#include "sweeps/multistart.hpp"

#include <omp.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/start_sampler.hpp"

namespace attain {

void MultiStartConfig::validate() const {
  if (starts < 1) throw InputError("starts = " + std::to_string(starts) + " must be at least 1");
  (void)parse_sampler_kind(sampler);
  if (threads < 1) throw InputError("threads = " + std::to_string(threads) + " must be at least 1");
  for (double v : {cost_tolerance, cost_floor, distance_tolerance, rank_tolerance})
    if (!(v >= 0.0) || !std::isfinite(v)) throw InputError("grouping tolerances must be non-negative numbers");
}

namespace {

double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// J(θ) with θ mapped from v ∈ [0, 1]^q (the box, per parameter): all parameters
// weigh alike for the optimiser, whatever their units or scales.
class UnitBoxObjective final : public BoxObjective, public BoxLeastSquares {
 public:
  UnitBoxObjective(const IdentificationProblem& p, SensitivityIntegrator& integrator)
      : p_(p), integrator_(integrator), lo_(p.theta_lower()), hi_(p.theta_upper()) {
    q_ = p.num_parameters();
    R_ = p.num_residuals();
    theta_.resize(q_);
    r_.resize(R_);
    S_.resize(static_cast<std::size_t>(R_) * q_);
  }
  [[nodiscard]] int num_residuals() const override { return R_; }

  double cost(const double* v) override { return p_.residuals(to_theta(v), r_.data(), nullptr, integrator_, &why_); }

  double cost_gradient(const double* v, double* g) override {
    const double J = p_.residuals(to_theta(v), r_.data(), S_.data(), integrator_, &why_);
    if (!std::isfinite(J)) return J;
    for (int j = 0; j < q_; ++j) {
      double acc = 0.0;
      for (int i = 0; i < R_; ++i) acc += S_[static_cast<std::size_t>(i) * q_ + j] * r_[i];
      g[j] = acc * range(j);
    }
    return J;
  }

  double residual_jacobian(const double* v, double* r, double* S) override {
    const double J = p_.residuals(to_theta(v), r, S, integrator_, &why_);
    if (std::isfinite(J))
      for (int i = 0; i < R_; ++i)
        for (int j = 0; j < q_; ++j) S[static_cast<std::size_t>(i) * q_ + j] *= range(j);
    return J;
  }

  const double* to_theta(const double* v) {
    for (int j = 0; j < q_; ++j) theta_[j] = lo_[j] + v[j] * range(j);
    return theta_.data();
  }
  // Zero for equal bounds: the parameter is held at its value, whatever v is.
  [[nodiscard]] double range(int j) const { return hi_[j] - lo_[j]; }
  [[nodiscard]] const std::string& why() const { return why_; }

 private:
  const IdentificationProblem& p_;
  SensitivityIntegrator& integrator_;
  std::vector<double> lo_, hi_, theta_, r_, S_;
  int q_ = 0, R_ = 0;
  std::string why_;
};

StartResult solve_start(const IdentificationProblem& problem, const MultiStartConfig& c, int id,
                        const std::vector<double>& v0, SensitivityIntegrator& integrator) {
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  StartResult r;
  r.id = id;
  UnitBoxObjective f(problem, integrator);
  const int q = problem.num_parameters();
  {
    const double* theta = f.to_theta(v0.data());
    r.alpha0 = problem.alpha_from_theta(std::vector<double>(theta, theta + q));
  }
  std::vector<double> v = v0;
  const std::vector<double> lo(q, 0.0), hi(q, 1.0);
  try {
    OptimizerSummary s;
    switch (c.method) {
      case OptimizerMethod::kLbfgsb: s = minimize_lbfgsb(f, lo, hi, v, c.optimizer); break;
      case OptimizerMethod::kThesisCg: s = minimize_thesis_cg(f, lo, hi, v, c.optimizer); break;
      case OptimizerMethod::kProjectedLm: s = minimize_projected_lm(f, lo, hi, v, c.optimizer); break;
    }
    const double* theta = f.to_theta(v.data());
    r.alpha = problem.alpha_from_theta(std::vector<double>(theta, theta + q));
    r.cost = s.cost;
    r.reason = s.reason;
    r.iterations = s.iterations;
    r.evaluations = s.evaluations();
    if (!std::isfinite(s.cost)) {
      r.failed = true;
      r.status = "failed: " + (f.why().empty() ? std::string(to_string(s.reason)) : f.why());
    } else {
      r.status = std::string(is_converged(s.reason) ? "ok: " : "stopped: ") + std::string(to_string(s.reason));
    }
  } catch (const std::exception& e) {
    r.failed = true;
    r.status = std::string("failed: ") + e.what();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  r.cpu_seconds = thread_cpu_seconds() - cpu0;
  return r;
}

}  // namespace

MultiStartOutcome run_multistart(const MultiStartConfig& c, const StartSink& sink,
                                 const std::vector<StartResult>* resume, const std::function<bool()>& stop) {
  c.validate();
  const IdentificationProblem problem(c.problem);
  const int q = problem.num_parameters();
  const StartSampler sampler(parse_sampler_kind(c.sampler), q, c.starts, c.seed);

  MultiStartOutcome out;
  out.starts.resize(c.starts);
  std::vector<char> done(c.starts, 0);
  if (resume != nullptr)
    for (const StartResult& r : *resume) {
      if (r.id < 0 || r.id >= c.starts)
        throw InputError("cannot resume: stored start " + std::to_string(r.id) + " is not one of this spec's " +
                         std::to_string(c.starts) + " starts");
      out.starts[r.id] = r;
      done[r.id] = 1;
    }
  std::atomic<bool> stopped{false};
#pragma omp parallel num_threads(c.threads)
  {
    // Each thread owns its CVODES memory; the problem and model are shared read-only.
    std::unique_ptr<SensitivityIntegrator> integrator = problem.make_integrator();
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < c.starts; ++i) {
      if (done[i]) continue;
      if (stopped.load(std::memory_order_relaxed) || (stop && stop())) {
        stopped.store(true, std::memory_order_relaxed);
        continue;  // no exception may leave the parallel region
      }
      out.starts[i] = solve_start(problem, c, i, sampler.point(i), *integrator);
      if (sink) {
#pragma omp critical(attain_start_sink)
        sink(out.starts[i]);
      }
    }
  }
  if (stopped) throw RunStopped("the identification was stopped before all starts were solved");

  // Optima: in the unit box, so that the distance tolerance means the same for every parameter.
  std::vector<double> costs;
  std::vector<std::vector<double>> scaled;
  const std::vector<double> lo = problem.theta_lower(), hi = problem.theta_upper();
  for (const StartResult& s : out.starts) {
    costs.push_back(s.failed ? std::nan("") : s.cost);
    std::vector<double> v(q, 0.0);
    if (!s.failed) {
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
  auto integrator = problem.make_integrator();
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
  }
  return out;
}

}  // namespace attain
