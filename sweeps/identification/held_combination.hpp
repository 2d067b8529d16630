// The identification's cost with a linear combination of the parameters held,
// c = Σ w_j α_j (natural units): what a profile point of a combination minimises.
// One member, the pivot k, is eliminated, α_k = (c − Σ_{j≠k} w_j α_j) / w_k, and
// the others are the optimiser's variables, on the unit box of their search scale
// as in UnitBoxObjective. A point where the eliminated α_k leaves its bounds is
// infeasible (J = +inf): the optimisers step back from it.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/optim/optimizer.hpp"
#include "engine/problems/identification_problem.hpp"
#include "engine/problems/terminal_solve.hpp"
#include "sweeps/campaign/task_status.hpp"
#include "sweeps/identification/unit_box_objective.hpp"

namespace attain::identification {

class HeldCombination final : public ParameterObjective {
 public:
  HeldCombination(const IdentificationProblem& p, IdentificationWorkspace& integrator, std::vector<double> weights,
                  int pivot, double value)
      : ParameterObjective(p, integrator), w_(std::move(weights)), k_(pivot), c_(value) {
    lo_ = p.theta_lower();
    hi_ = p.theta_upper();
    for (const auto& e : p.data().estimated) {
      alo_.push_back(e.lower);
      ahi_.push_back(e.upper);
      log_.push_back(e.scale == ParameterScale::kLog);
    }
    theta_.resize(q_);
    r_.resize(R_);
    S_.resize(static_cast<std::size_t>(R_) * q_);
    ATTAIN_ASSERT(w_.size() == static_cast<std::size_t>(q_) && w_[k_] != 0.0, "the pivot is a member");
  }

  double cost(const double* v) override {
    if (!to_theta(v)) return std::numeric_limits<double>::infinity();
    return p_.residuals(theta_.data(), r_.data(), nullptr, integrator_, &why_);
  }
  double cost_gradient(const double* v, double* g) override {
    const double J = residual_jacobian(v, r_.data(), S_.data());
    if (!std::isfinite(J)) return J;
    for (int j = 0; j < q_; ++j) {
      double acc = 0.0;
      for (int i = 0; i < R_; ++i) acc += S_[static_cast<std::size_t>(i) * q_ + j] * r_[i];
      g[j] = acc;
    }
    return J;
  }
  // ∂r/∂v_j = (S_j + S_k ∂θ_k/∂θ_j) · range_j, ∂θ_k/∂θ_j = −(w_j/w_k) (∂θ_k/∂α_k)(∂α_j/∂θ_j); 0 for v_k.
  double residual_jacobian(const double* v, double* r, double* S) override {
    if (!to_theta(v)) return std::numeric_limits<double>::infinity();
    const double J = p_.residuals(theta_.data(), r, S, integrator_, &why_);
    if (!std::isfinite(J)) return J;
    const std::vector<double> a = p_.alpha_from_theta(theta_);
    const double dtk_dak = log_[k_] ? 1.0 / a[k_] : 1.0;
    for (int i = 0; i < R_; ++i) {
      double* row = S + static_cast<std::size_t>(i) * q_;
      const double sk = row[k_];
      for (int j = 0; j < q_; ++j) {
        if (j == k_) continue;
        const double daj_dtj = log_[j] ? a[j] : 1.0;
        row[j] = (row[j] - sk * dtk_dak * (w_[j] / w_[k_]) * daj_dtj) * (hi_[j] - lo_[j]);
      }
      row[k_] = 0.0;
    }
    return J;
  }

  // θ from v (θ_k eliminated); false when α_k leaves its bounds or is not a number.
  bool to_theta(const double* v) {
    double rest = c_;
    for (int j = 0; j < q_; ++j) {
      if (j == k_) continue;
      theta_[j] = lo_[j] + v[j] * (hi_[j] - lo_[j]);
      rest -= w_[j] * (log_[j] ? std::exp(theta_[j]) : theta_[j]);
    }
    const double ak = rest / w_[k_];
    if (!(ak >= alo_[k_] && ak <= ahi_[k_])) return false;
    theta_[k_] = log_[k_] ? std::log(ak) : ak;
    return true;
  }
  [[nodiscard]] const std::vector<double>& theta() const { return theta_; }
  // v of a θ (v_k, unused, 0).
  [[nodiscard]] std::vector<double> to_unit(const std::vector<double>& theta) const {
    std::vector<double> v(q_, 0.0);
    for (int j = 0; j < q_; ++j)
      if (j != k_ && hi_[j] > lo_[j]) v[j] = std::clamp((theta[j] - lo_[j]) / (hi_[j] - lo_[j]), 0.0, 1.0);
    return v;
  }

  std::vector<double> theta_at(const double* v) override {
    to_theta(v);  // feasible: the optimisers keep only points where J is finite
    return theta_;
  }

 private:
  std::vector<double> w_;
  int k_ = 0;
  double c_ = 0.0;
  std::vector<double> lo_, hi_, alo_, ahi_, theta_, r_, S_;
  std::vector<bool> log_;
};

}  // namespace attain::identification
