#include "sweeps/identification/profile.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include <Eigen/Dense>

#include "engine/errors.hpp"
#include "engine/validate.hpp"
#include "sweeps/campaign/round_executor.hpp"
#include "sweeps/identification/held_combination.hpp"
#include "sweeps/identification/unit_box_objective.hpp"

namespace attain {

void ProfileConfig::validate() const {
  identification.validate();
  const IdentificationProblem p(identification.problem);
  const int q = p.num_parameters();
  if (!(level > 0.0 && level < 1.0))
    throw InputError("profile.level", format_number(level) + " must lie in (0, 1), e.g. 0.95");
  // Below 1e-6 of the range a step moves a parameter by less than the optimiser resolves
  // (and 1e-17 by nothing at all: the walk would end at once, read as a bound).
  if (!(step >= 1e-6 && step <= 0.5))
    throw InputError("profile.step", format_number(step) + " must lie in [1e-6, 0.5] (a fraction of the range)");
  if (max_steps < 1 || max_steps > 100000)
    throw InputError("profile.max_steps", std::to_string(max_steps) + " must be between 1 and 100000");
  if (static_cast<int>(theta_hat.size()) != q)
    throw InputError("profile", "the best estimate has " + std::to_string(theta_hat.size()) + " values for " +
                                    std::to_string(q) + " parameters");
  if (!std::isfinite(best_cost)) throw InputError("profile", "the identification has no best estimate to profile from");
  const std::vector<double> lo = p.theta_lower(), hi = p.theta_upper();
  for (const ProfileCombination& c : combinations) {
    if (c.weights.size() != static_cast<std::size_t>(q))
      throw InputError("profile.combinations", "'" + c.name + "' has " + std::to_string(c.weights.size()) +
                                                   " weights for " + std::to_string(q) + " parameters");
    bool any = false;
    for (int j = 0; j < q; ++j) {
      if (!std::isfinite(c.weights[j]))
        throw InputError("profile.combinations", "'" + c.name + "' has a non-finite weight");
      if (c.weights[j] != 0.0 && !(hi[j] > lo[j]))
        throw InputError("profile.combinations",
                         "'" + c.name + "' holds '" + p.data().estimated[j].name + "', which is fixed (equal bounds)");
      any = any || c.weights[j] != 0.0;
    }
    if (!any) throw InputError("profile.combinations", "'" + c.name + "' has no parameter with a non-zero weight");
  }
  for (int j : parameters) {
    if (j < 0 || j >= q) throw InputError("profile.parameters", "index " + std::to_string(j) + " is not estimated");
    if (!(hi[j] > lo[j]))
      throw InputError("profile.parameters",
                       "'" + p.data().estimated[j].name + "' is held fixed (equal bounds): it has no profile");
  }
}

double chi2_quantile_1(double level) {
  // χ²₁(level) = z², Φ(z) = (1 + level)/2: z by Newton on erf from a bracketing guess.
  const double target = 0.5 * (1.0 + level);
  double z = 1.0;
  for (int k = 0; k < 100; ++k) {
    const double f = 0.5 * std::erfc(-z / std::sqrt(2.0)) - target;
    const double df = std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
    const double next = std::clamp(z - f / df, 0.5 * z, 2.0 * z + 1.0);
    if (std::abs(next - z) <= 1e-15 * z) return next * next;
    z = next;
  }
  return z * z;
}

double profile_threshold(const ProfileConfig& c) {
  const double chi2 = chi2_quantile_1(c.level);
  if (is_likelihood(c.identification.problem.noise_kind())) return 0.5 * chi2;
  const IdentificationProblem p(c.identification.problem);
  const int dof = std::max(1, p.num_residuals() - p.num_parameters());
  const MultiStartConfig& m = c.identification;
  return std::max(0.5 * chi2 * (2.0 * c.best_cost / dof), m.cost_tolerance * std::max(c.best_cost, m.cost_floor));
}

const char* to_string(IntervalEnd end) {
  switch (end) {
    case IntervalEnd::kCrossed:
      return "crossed";
    case IntervalEnd::kBound:
      return "bound";
    case IntervalEnd::kFailed:
      return "failed";
    case IntervalEnd::kSteps:
      return "steps";
  }
  return "failed";
}

namespace {

struct ProfileTask {
  int id = 0;
  int parameter = 0, direction = 0, step = 0;
  double value = 0.0;
  std::vector<double> warm;  // θ to start from: the walk's previous point
};

class ProfileSolver {
 public:
  using Task = ProfileTask;
  using Part = ProfilePoint;
  using Result = ProfilePoint;
  using Scratch = std::unique_ptr<IdentificationWorkspace>;

  ProfileSolver(const IdentificationProblem& problem, const MultiStartConfig& c,
                const std::vector<ProfileCombination>& combinations)
      : problem_(problem), c_(c), combinations_(combinations) {}

  [[nodiscard]] int task_id(const ProfileTask& t) const { return t.id; }
  [[nodiscard]] int parts(const ProfileTask&) const { return 1; }
  [[nodiscard]] Scratch make_scratch() const { return problem_.make_workspace(); }
  [[nodiscard]] bool settles(const ProfilePoint&) const { return false; }
  [[nodiscard]] ProfilePoint assemble(const ProfileTask&, std::vector<std::optional<ProfilePoint>>& parts,
                                      Scratch&) const {
    return std::move(*parts.front());
  }
  void check_resumed(const ProfileTask& t, const ProfilePoint& r) const {
    if (r.parameter != t.parameter || r.direction != t.direction || r.step != t.step || r.value != t.value)
      throw InputError("cannot resume: stored profile point " + std::to_string(t.id) +
                       " is not the point this profile plans (another identification or other settings?)");
  }

  [[nodiscard]] ProfilePoint solve_part(const ProfileTask& t, int, Scratch& integrator) const {
    ProfilePoint r;
    r.id = t.id;
    r.parameter = t.parameter;
    r.direction = t.direction;
    r.step = t.step;
    r.value = t.value;
    const int q = problem_.num_parameters();
    if (t.parameter >= q) return solve_combination(t, std::move(r), *integrator);
    std::vector<double> lo = problem_.theta_lower(), hi = problem_.theta_upper();
    lo[t.parameter] = hi[t.parameter] = t.value;  // held: its range is zero
    identification::UnitBoxObjective f(problem_, *integrator, lo, hi);
    std::vector<double> warm = t.warm;
    warm[t.parameter] = t.value;
    minimize_point(f, f.to_unit(warm), r);
    return r;
  }

 private:
  // The point's optimum over the others from v, into r (its θ, cost, counts, status, trace).
  void minimize_point(identification::ParameterObjective& f, std::vector<double> v, ProfilePoint& r) const {
    try {
      const OptimizerSummary s = f.minimize(c_.method, c_.optimizer, v);
      r.theta = f.theta_at(v.data());
      r.cost = s.cost;
      r.iterations = s.iterations;
      r.evaluations = s.evaluations();
      r.status = f.status_of(s);
      r.trace = f.trace_of(s);
    } catch (const InternalError&) {
      throw;
    } catch (const std::exception& e) {
      r.status = TaskStatus::failure(e.what());
    }
  }

  // The combination's value held: the member eliminated is the one with the most
  // room (|w_j| times its range) whose value from the warm start is in its bounds.
  ProfilePoint solve_combination(const ProfileTask& t, ProfilePoint r, IdentificationWorkspace& integrator) const {
    const int q = problem_.num_parameters();
    const std::vector<double>& w = combinations_[t.parameter - q].weights;
    const std::vector<double> alpha = problem_.alpha_from_theta(t.warm);
    const auto& est = problem_.data().estimated;
    int pivot = -1;
    double room = 0.0;
    for (int k = 0; k < q; ++k) {
      if (w[k] == 0.0) continue;
      double rest = t.value;
      for (int j = 0; j < q; ++j)
        if (j != k) rest -= w[j] * alpha[j];
      const double ak = rest / w[k];
      const double here = std::abs(w[k]) * (est[k].upper - est[k].lower);
      if (ak >= est[k].lower && ak <= est[k].upper && here > room) pivot = k, room = here;
    }
    if (pivot < 0) {
      r.status = TaskStatus::failure(
          "no member of the combination can take up the change from the last point "
          "within its bounds");
      return r;
    }
    identification::HeldCombination f(problem_, integrator, w, pivot, t.value);
    minimize_point(f, f.to_unit(t.warm), r);
    return r;
  }

  const IdentificationProblem& problem_;
  const MultiStartConfig& c_;
  const std::vector<ProfileCombination>& combinations_;
};

// A crossing is closed in on by this many bisections of the step that crossed it
// (the interval's end to 1/16 of a step where the profile is not quadratic: the
// edge of a set of equally good parameters rises from flat).
constexpr int kBisections = 4;

struct Walk {
  int parameter = 0, direction = 0;
  double h = 0.0;  // the step in θ
  int steps = 0;   // taken so far
  int last = -1;   // index of the walk's last point (−1: the best estimate)
  int below = -1;  // its last point under the threshold (−1: the best estimate)
  int above = -1;  // once crossed: the nearest point over it
  int bisections = 0;
  std::optional<IntervalEnd> end;  // why it ended; empty while it goes on
};

// The θ where the walk's profile crosses ΔJ, between its last two points: linear
// in √ΔJ, which is linear in θ where the profile is quadratic.
}  // namespace

std::vector<double> combination_gradient(const IdentificationProblem& p, const ProfileCombination& c,
                                         const std::vector<double>& alpha) {
  std::vector<double> g(alpha.size());
  for (std::size_t j = 0; j < alpha.size(); ++j)
    g[j] = c.weights[j] * (p.data().estimated[j].scale == ParameterScale::kLog ? alpha[j] : 1.0);
  return g;
}

double combination_variance(const Eigen::MatrixXd& H, const std::vector<double>& g) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  if (s.size() == 0 || !(s[0] > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Map<const Eigen::VectorXd> gv(g.data(), static_cast<Eigen::Index>(g.size()));
  const Eigen::VectorXd ug = svd.matrixU().transpose() * gv;
  double var = 0.0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] > 1e-10 * s[0]) {
      var += ug[i] * ug[i] / s[i];
    } else if (std::abs(ug[i]) > 1e-6 * gv.norm()) {
      return std::numeric_limits<double>::infinity();  // along a direction the data do not determine
    }
  }
  return var;
}

namespace {

double crossing(double v0, double d0, double v1, double d1, double threshold) {
  const double r0 = std::sqrt(std::max(d0, 0.0)), r1 = std::sqrt(d1), rt = std::sqrt(threshold);
  if (!(r1 > r0)) return v1;
  return v0 + (rt - r0) / (r1 - r0) * (v1 - v0);
}

}  // namespace

ProfileOutcome run_profiles(const ProfileConfig& config, const ProfileSink& sink,
                            const std::vector<ProfilePoint>* resume, const std::function<bool()>& stop) {
  config.validate();
  const IdentificationProblem problem(config.identification.problem);
  const int q = problem.num_parameters();
  std::vector<int> parameters = config.parameters;
  if (parameters.empty() && config.combinations.empty()) {
    const std::vector<double> lo = problem.theta_lower(), hi = problem.theta_upper();
    for (int j = 0; j < q; ++j)
      if (hi[j] > lo[j]) parameters.push_back(j);
  }
  // Every coordinate a walk holds: parameter j < q (θ_j), combination m as q + m
  // (Σ w α): its value at the best estimate and its bounds.
  const int coordinates = q + static_cast<int>(config.combinations.size());
  std::vector<double> hat = config.theta_hat, lo = problem.theta_lower(), hi = problem.theta_upper();
  const std::vector<double> alpha_hat = problem.alpha_from_theta(config.theta_hat);
  for (const ProfileCombination& c : config.combinations) {
    double a = 0.0, b = 0.0;
    for (int j = 0; j < q; ++j) {
      const auto& e = problem.data().estimated[j];
      a += std::min(c.weights[j] * e.lower, c.weights[j] * e.upper);
      b += std::max(c.weights[j] * e.lower, c.weights[j] * e.upper);
    }
    hat.push_back(c.value(alpha_hat));
    lo.push_back(a);
    hi.push_back(b);
    parameters.push_back(static_cast<int>(hat.size()) - 1);
  }
  ProfileOutcome out;
  out.threshold = profile_threshold(config);
  // Each walk's step: a fraction of the range, or a quarter of the interval the
  // Hessian predicts (√(2ΔJ [H⁻¹]_jj) each side) where that is smaller.
  std::vector<double> predicted(static_cast<std::size_t>(coordinates), std::numeric_limits<double>::infinity());
  if (config.hessian.size() == static_cast<std::size_t>(q) * q) {
    Eigen::MatrixXd H(q, q);
    for (int i = 0; i < q; ++i)
      for (int k = 0; k < q; ++k) H(i, k) = config.hessian[static_cast<std::size_t>(i) * q + k];
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(H);
    if (lu.isInvertible()) {
      const Eigen::MatrixXd C = lu.inverse();
      for (int j = 0; j < q; ++j)
        if (C(j, j) > 0.0 && std::isfinite(C(j, j))) predicted[j] = std::sqrt(2.0 * out.threshold * C(j, j));
    }
    // A combination's: gᵀ H⁺ g with g its gradient in θ; the pseudo-inverse, since
    // an identifiable combination of non-identifiable parameters lies in H's range.
    for (std::size_t m = 0; m < config.combinations.size(); ++m) {
      const double var = combination_variance(H, combination_gradient(problem, config.combinations[m], alpha_hat));
      if (var > 0.0 && std::isfinite(var)) predicted[q + m] = std::sqrt(2.0 * out.threshold * var);
    }
  }
  std::vector<Walk> walks;
  for (int j : parameters)
    for (int dir : {-1, +1}) {
      Walk w;
      w.parameter = j;
      w.direction = dir;
      w.h = std::min(config.step * (hi[j] - lo[j]), 0.25 * predicted[j]);
      walks.push_back(w);
    }
  campaign::Campaign<ProfilePoint> campaign({config.identification.threads, sink, resume, stop, nullptr});
  const ProfileSolver solver(problem, config.identification, config.combinations);
  int next_id = 0;
  for (;;) {
    std::vector<ProfileTask> tasks;
    std::vector<std::size_t> of_walk;
    for (std::size_t w = 0; w < walks.size(); ++w) {
      Walk& walk = walks[w];
      if (walk.end) continue;
      const int j = walk.parameter;
      auto value_of = [&](int i) { return i < 0 ? hat[j] : out.points[i].value; };
      const double from = value_of(walk.below);
      double value = walk.above >= 0 ? 0.5 * (from + value_of(walk.above)) : from + walk.direction * walk.h;
      value = std::clamp(value, lo[j], hi[j]);
      if (value == from) {  // at the bound already
        walk.end = IntervalEnd::kBound;
        continue;
      }
      tasks.push_back({next_id++, j, walk.direction, walk.steps + 1, value,
                       walk.below < 0 ? config.theta_hat : out.points[walk.below].theta});
      of_walk.push_back(w);
    }
    if (tasks.empty()) break;
    std::vector<ProfilePoint> done = campaign.run_round(solver, tasks);
    ++out.rounds;
    for (std::size_t k = 0; k < done.size(); ++k) {
      Walk& walk = walks[of_walk[k]];
      out.points.push_back(std::move(done[k]));
      const ProfilePoint& p = out.points.back();
      const int index = static_cast<int>(out.points.size()) - 1;
      walk.last = index;
      ++walk.steps;
      const bool over = p.cost - config.best_cost > out.threshold;
      if (walk.above >= 0) {  // closing in on the crossing
        (over || p.status.failed() ? walk.above : walk.below) = index;
        if (++walk.bisections >= kBisections) walk.end = IntervalEnd::kCrossed;
      } else if (p.status.failed()) {
        walk.end = IntervalEnd::kFailed;
      } else if (over) {
        walk.above = index;
        if (kBisections == 0) walk.end = IntervalEnd::kCrossed;
      } else {
        walk.below = index;
        if (p.value == (walk.direction < 0 ? lo[p.parameter] : hi[p.parameter]))
          walk.end = IntervalEnd::kBound;
        else if (walk.steps >= config.max_steps)
          walk.end = IntervalEnd::kSteps;
      }
    }
  }

  for (int j : parameters) {
    ParameterProfile prof;
    prof.parameter = j;
    for (int i = 0; i < static_cast<int>(out.points.size()); ++i)
      if (out.points[i].parameter == j) prof.points.push_back(i);
    prof.points.push_back(-1);  // the best estimate
    std::sort(prof.points.begin(), prof.points.end(), [&](int a, int b) {
      const double va = a < 0 ? hat[j] : out.points[a].value;
      const double vb = b < 0 ? hat[j] : out.points[b].value;
      return va < vb;
    });
    for (const Walk& walk : walks) {
      if (walk.parameter != j) continue;
      double end = std::numeric_limits<double>::quiet_NaN();
      if (walk.end == IntervalEnd::kCrossed) {
        const double v0 = walk.below < 0 ? hat[j] : out.points[walk.below].value;
        const double d0 = walk.below < 0 ? 0.0 : out.points[walk.below].cost - config.best_cost;
        const ProfilePoint& a = out.points[walk.above];
        end = a.status.failed() ? v0 : crossing(v0, d0, a.value, a.cost - config.best_cost, out.threshold);
      }
      (walk.direction < 0 ? prof.lower : prof.upper) = end;
      (walk.direction < 0 ? prof.lower_end : prof.upper_end) = walk.end.value_or(IntervalEnd::kFailed);
    }
    out.profiles.push_back(std::move(prof));
  }
  return out;
}

}  // namespace attain
