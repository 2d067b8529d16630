// The identification's cost as the optimisers see it: J(θ) with θ mapped from
// v ∈ [0, 1]^q, so that all parameters weigh alike whatever their units or scales;
// what a start (multistart.cpp) and a profile point (profile.cpp) minimise.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/optim/optimizer.hpp"
#include "engine/problems/identification_problem.hpp"
#include "engine/problems/terminal_solve.hpp"
#include "sweeps/campaign/task_status.hpp"

namespace attain::identification {

// What a start or a profile point minimises: J over v ∈ [0, 1]^q, whatever maps v
// to θ (UnitBoxObjective; HeldCombination, which eliminates one parameter). The
// solve, its status and its trace are the same for every such map.
class ParameterObjective : public BoxObjective, public BoxLeastSquares {
 public:
  ParameterObjective(const IdentificationProblem& p, IdentificationWorkspace& integrator)
      : p_(p), integrator_(integrator), q_(p.num_parameters()), R_(p.num_residuals()) {}
  [[nodiscard]] int num_residuals() const override { return R_; }
  // θ at the optimiser's v (an accepted iterate, so a feasible one).
  virtual std::vector<double> theta_at(const double* v) = 0;

  // Minimises J over the unit box with `method`, from v, which it leaves at the result.
  // A trace (options.record_trace) keeps the iterates, for trace_of.
  OptimizerSummary minimize(OptimizerMethod method, OptimizerOptions options, std::vector<double>& v) {
    const std::vector<double> lo(q_, 0.0), hi(q_, 1.0);
    options.record_iterates = options.record_trace;
    switch (method) {
      case OptimizerMethod::kLbfgsb:
        return minimize_lbfgsb(*this, lo, hi, v, options);
      case OptimizerMethod::kThesisCg:
        return minimize_thesis_cg(*this, lo, hi, v, options);
      case OptimizerMethod::kProjectedLm:
        return minimize_projected_lm(*this, lo, hi, v, options);
    }
    ATTAIN_ASSERT(false, "every optimiser method is handled");
    return {};
  }
  // A solve's status: finished for its stop reason, or failed with the integrator's words.
  [[nodiscard]] TaskStatus status_of(const OptimizerSummary& s) const {
    return std::isfinite(s.cost)
               ? TaskStatus::finished(s.reason)
               : TaskStatus::failure(why_.empty() ? std::string(to_string(s.reason)) : why_, s.reason);
  }
  // A solve's trace as a task's, its iterates as natural parameters (empty when it kept none).
  [[nodiscard]] TaskTrace trace_of(const OptimizerSummary& s) {
    TaskTrace trace;
    if (s.trace.empty()) return trace;
    trace.parameters = q_;
    std::vector<double> alpha;
    for (std::size_t k = 0; k < s.trace.size(); ++k) {
      const std::vector<double> a = p_.alpha_from_theta(theta_at(s.iterates.data() + k * static_cast<std::size_t>(q_)));
      alpha.insert(alpha.end(), a.begin(), a.end());
    }
    trace.append(0, s, alpha);
    return trace;
  }
  [[nodiscard]] const std::string& why() const { return why_; }

 protected:
  const IdentificationProblem& p_;
  IdentificationWorkspace& integrator_;
  int q_ = 0, R_ = 0;
  std::string why_;  // the integrator's words for the last failed evaluation
};

// J(θ) with θ mapped from v ∈ [0, 1]^q (the box, per parameter): all parameters
// weigh alike for the optimiser, whatever their units or scales.
class UnitBoxObjective final : public ParameterObjective {
 public:
  UnitBoxObjective(const IdentificationProblem& p, IdentificationWorkspace& integrator)
      : UnitBoxObjective(p, integrator, p.theta_lower(), p.theta_upper()) {}
  // Other bounds on θ (a profile holds one parameter: equal bounds).
  UnitBoxObjective(const IdentificationProblem& p, IdentificationWorkspace& integrator, std::vector<double> lower,
                   std::vector<double> upper)
      : ParameterObjective(p, integrator), lo_(std::move(lower)), hi_(std::move(upper)) {
    theta_.resize(q_);
    r_.resize(R_);
    S_.resize(static_cast<std::size_t>(R_) * q_);
  }
  double cost(const double* v) override {
    return seen(p_.residuals(to_theta(v), r_.data(), nullptr, integrator_, &why_));
  }
  double cost_gradient(const double* v, double* g) override {
    const double J = seen(p_.residuals(to_theta(v), r_.data(), S_.data(), integrator_, &why_));
    if (!std::isfinite(J)) return J;
    remember(v, r_.data(), S_.data());
    for (int j = 0; j < q_; ++j) {
      double acc = 0.0;
      for (int i = 0; i < R_; ++i) acc += S_[static_cast<std::size_t>(i) * q_ + j] * r_[i];
      g[j] = acc * range(j);
    }
    return J;
  }
  double residual_jacobian(const double* v, double* r, double* S) override {
    const double J = seen(p_.residuals(to_theta(v), r, S, integrator_, &why_));
    if (std::isfinite(J)) {
      remember(v, r, S);
      for (int i = 0; i < R_; ++i)
        for (int j = 0; j < q_; ++j) S[static_cast<std::size_t>(i) * q_ + j] *= range(j);
    }
    return J;
  }
  // v of a θ in the bounds (0 for a parameter held).
  [[nodiscard]] std::vector<double> to_unit(const std::vector<double>& theta) const {
    std::vector<double> v(q_, 0.0);
    for (int j = 0; j < q_; ++j)
      if (range(j) > 0.0) v[j] = std::clamp((theta[j] - lo_[j]) / range(j), 0.0, 1.0);
    return v;
  }
  const double* to_theta(const double* v) {
    for (int j = 0; j < q_; ++j) theta_[j] = lo_[j] + v[j] * range(j);
    return theta_.data();
  }
  std::vector<double> theta_at(const double* v) override {
    const double* theta = to_theta(v);
    return {theta, theta + q_};
  }
  // Zero for equal bounds: the parameter is held at its value, whatever v is.
  [[nodiscard]] double range(int j) const { return hi_[j] - lo_[j]; }

  // J of the first evaluation: the optimisers all begin at the starting point.
  [[nodiscard]] double first_cost() const { return first_cost_; }

  // ∇J = Sᵀr and SᵀS at v, on the θ scale: from one of the last evaluations when it
  // was at v (the optimiser's accepted point, usually, before a rejected trial or
  // two), else from one more. False when J is not finite there.
  bool derivatives_at(const std::vector<double>& v, std::vector<double>& grad, std::vector<double>& hess) {
    const Evaluation* e = nullptr;
    for (const Evaluation& k : recent_)
      if (k.v == v) e = &k;
    if (e == nullptr) {
      std::vector<double> r(R_), S(static_cast<std::size_t>(R_) * q_);
      if (!std::isfinite(p_.residuals(to_theta(v.data()), r.data(), S.data(), integrator_, &why_))) return false;
      remember(v.data(), r.data(), S.data());
      e = &recent_[(next_ + recent_.size() - 1) % recent_.size()];
    }
    grad.assign(q_, 0.0);
    hess.assign(static_cast<std::size_t>(q_) * q_, 0.0);
    for (int i = 0; i < R_; ++i) {
      const double* row = e->S.data() + static_cast<std::size_t>(i) * q_;
      for (int j = 0; j < q_; ++j) {
        grad[j] += row[j] * e->r[i];
        for (int k = 0; k < q_; ++k) hess[static_cast<std::size_t>(j) * q_ + k] += row[j] * row[k];
      }
    }
    return true;
  }

 private:
  double seen(double J) {
    if (!have_first_) first_cost_ = J, have_first_ = true;
    return J;
  }
  struct Evaluation {
    std::vector<double> v, r, S;  // S = ∂r/∂θ, before the unit-box scaling
  };
  void remember(const double* v, const double* r, const double* S) {
    Evaluation& e = recent_[next_];
    next_ = (next_ + 1) % recent_.size();
    e.v.assign(v, v + q_);
    e.r.assign(r, r + R_);
    e.S.assign(S, S + static_cast<std::size_t>(R_) * q_);
  }

  std::vector<double> lo_, hi_, theta_, r_, S_;
  bool have_first_ = false;
  double first_cost_ = std::numeric_limits<double>::quiet_NaN();
  std::array<Evaluation, 3> recent_;  // the last evaluations with S, a ring
  std::size_t next_ = 0;
};

}  // namespace attain::identification
