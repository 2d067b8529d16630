#include "engine/problems/switching_time_problem.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "engine/errors.hpp"
#include "engine/integrators/dopri5_tableau.hpp"

namespace attain {

std::vector<double> BangBangControl::times_of(int j) const {
  std::vector<double> t;
  for (int k = 0; k < num_switches(); ++k)
    if (switch_control[k] == j) t.push_back(switch_times[k]);
  return t;
}

InputSignal BangBangControl::as_input() const {
  // Zero-length arcs are dropped: the input's breakpoints must increase.
  std::vector<double> times{0.0};
  std::vector<double> values(arc(0), arc(0) + num_controls);
  for (int k = 0; k < num_switches(); ++k) {
    const double s = switch_times[k];
    if (s <= times.back()) {
      std::copy(arc(k + 1), arc(k + 1) + num_controls, values.end() - num_controls);
      continue;
    }
    times.push_back(s);
    values.insert(values.end(), arc(k + 1), arc(k + 1) + num_controls);
  }
  return InputSignal::piecewise_constant(std::move(times), std::move(values), num_controls);
}

namespace {

using namespace dopri5;  // the pair's coefficients (dopri5_tableau.hpp)

// y = [x (n); M (n × q, column-major)] with y' = [f(t, x, u); f_x M]: the state and
// q columns of its variational equation, under one constant control.
class ArcIntegrator {
 public:
  ArcIntegrator(const Model& model, const double* p, int q, const ArcIntegrationOptions& options)
      : model_(model),
        p_(p),
        n_(model.num_states()),
        q_(q),
        options_(options),
        size_(n_ * (1 + q)),
        fx_(n_ * n_),
        fu_(n_ * model.num_controls()),
        ft_(n_) {
    for (auto& k : k_) k.resize(size_);
    stage_.resize(size_);
    y_new_.resize(size_);
  }

  // f(t, x, u) into dx.
  void rhs(double t, const double* x, const double* u, double* dx) const { model_.rhs(t, x, u, p_, dx); }

  // Advances y from t to t_end (exactly) under u; h is the step carried from call to call.
  bool advance(double& t, double t_end, const double* u, Eigen::VectorXd& y, double& h, long& steps, std::string& why) {
    if (!(t_end > t)) return true;
    if (!derivative(t, y.data(), u, k_[0].data())) {
      why = "the model's right-hand side is not finite at t = " + std::to_string(t);
      return false;
    }
    if (!(h > 0.0)) h = 1e-3 * (t_end - t);
    while (t < t_end) {
      if (++steps > options_.max_steps) {
        why = "the accurate integration needs more than " + std::to_string(options_.max_steps) + " steps";
        return false;
      }
      const bool last = t + h >= t_end - 4e-16 * std::abs(t_end);
      const double step = last ? t_end - t : h;
      bool finite = true;
      auto stage = [&](double tc, auto&& combine, Eigen::VectorXd& k_out) {
        for (int i = 0; i < size_; ++i) stage_[i] = y[i] + step * combine(i);
        finite = finite && derivative(tc, stage_.data(), u, k_out.data());
      };
      const auto& k1 = k_[0];
      auto &k2 = k_[1], &k3 = k_[2], &k4 = k_[3], &k5 = k_[4], &k6 = k_[5], &k7 = k_[6];
      stage(
          t + c2 * step, [&](int i) { return a21 * k1[i]; }, k2);
      if (finite)
        stage(
            t + c3 * step, [&](int i) { return a31 * k1[i] + a32 * k2[i]; }, k3);
      if (finite)
        stage(
            t + c4 * step, [&](int i) { return a41 * k1[i] + a42 * k2[i] + a43 * k3[i]; }, k4);
      if (finite)
        stage(
            t + c5 * step, [&](int i) { return a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]; }, k5);
      if (finite)
        stage(
            t + step, [&](int i) { return a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]; }, k6);
      double err = INFINITY;
      if (finite) {
        for (int i = 0; i < size_; ++i)
          y_new_[i] = y[i] + step * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
        finite = derivative(t + step, y_new_.data(), u, k7.data());
      }
      if (finite) {
        double sum = 0.0;
        for (int i = 0; i < size_; ++i) {
          const double e = step * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
          const double scale = options_.atol + options_.rtol * std::max(std::abs(y[i]), std::abs(y_new_[i]));
          sum += (e / scale) * (e / scale);
        }
        err = std::sqrt(sum / size_);
      }
      if (!(err <= 1.0)) {
        h = step * (std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.25);
        if (!(h > 1e-15 * std::max(1.0, std::abs(t)))) {
          why = finite ? "the accurate integration's step fell below rounding at t = " + std::to_string(t)
                       : "the model's right-hand side stays non-finite near t = " + std::to_string(t);
          return false;
        }
        continue;
      }
      t = last ? t_end : t + step;
      y.swap(y_new_);
      k_[0].swap(k_[6]);  // first same as last
      const double grow = err > 0.0 ? std::min(5.0, 0.9 * std::pow(err, -0.2)) : 5.0;
      // A last step cut short says nothing about the step the error allows.
      if (!last || step >= h) h = step * std::max(grow, 0.2);
    }
    return true;
  }

 private:
  bool derivative(double t, const double* y, const double* u, double* dy) {
    model_.rhs_jacobian(t, y, u, p_, dy, fx_.data(), fu_.data(), ft_.data());
    if (q_ > 0) {
      const Eigen::Map<const Eigen::MatrixXd> fx(fx_.data(), n_, n_);
      const Eigen::Map<const Eigen::MatrixXd> m(y + n_, n_, q_);
      Eigen::Map<Eigen::MatrixXd>(dy + n_, n_, q_).noalias() = fx * m;
    }
    for (int i = 0; i < size_; ++i)
      if (!std::isfinite(dy[i])) return false;
    return true;
  }

  const Model& model_;
  const double* p_;
  int n_, q_;
  ArcIntegrationOptions options_;
  int size_;
  std::vector<double> fx_, fu_, ft_;
  Eigen::VectorXd k_[7], stage_, y_new_;
};

IntegrationStatus failed(std::string why, long steps) {
  IntegrationStatus s;
  s.ok = false;
  s.message = std::move(why);
  s.steps = steps;
  return s;
}

std::string check_control(const BangBangControl& c, int m) {
  const int K = c.num_switches();
  if (c.num_controls != m)
    return "the control has " + std::to_string(c.num_controls) + " components, the model " + std::to_string(m);
  if (static_cast<int>(c.arc_values.size()) != (K + 1) * m || static_cast<int>(c.switch_control.size()) != K)
    return "the control's arcs do not match its switches";
  if (!(c.tau > 0.0) || !std::isfinite(c.tau)) return "the final time is not positive";
  for (int k = 0; k < K; ++k) {
    const double s = c.switch_times[k];
    if (!(s >= 0.0 && s <= c.tau) || (k > 0 && s < c.switch_times[k - 1]))
      return "the switching times are not ordered within [0, tau]";
  }
  return {};
}

}  // namespace

SwitchingTimeProblem::SwitchingTimeProblem(DynamicsPtr model, std::vector<double> parameters, std::vector<double> x0,
                                           std::vector<double> target, std::vector<double> weights,
                                           ArcIntegrationOptions options)
    : model_(std::move(model)),
      p_(std::move(parameters)),
      x0_(std::move(x0)),
      target_(std::move(target)),
      weights_(std::move(weights)),
      options_(options) {
  ATTAIN_ASSERT(model_ != nullptr, "SwitchingTimeProblem: no model");
  const auto n = static_cast<std::size_t>(model_->num_states());
  if (x0_.size() != n)
    throw InputError("x0", "has " + std::to_string(x0_.size()) + " values, the model " + std::to_string(n) + " states");
  if (target_.size() != n)
    throw InputError("target",
                     "has " + std::to_string(target_.size()) + " values, the model " + std::to_string(n) + " states");
  if (p_.size() != static_cast<std::size_t>(model_->num_parameters()))
    throw InputError("parameters", "has " + std::to_string(p_.size()) + " values, the model " +
                                       std::to_string(model_->num_parameters()) + " parameters");
  if (weights_.empty()) weights_.assign(n, 1.0);
  if (weights_.size() != n)
    throw InputError("weights",
                     "has " + std::to_string(weights_.size()) + " values, the model " + std::to_string(n) + " states");
  for (std::size_t i = 0; i < n; ++i)
    if (weights_[i] != 0.0) rows_.push_back(static_cast<int>(i));
}

IntegrationStatus SwitchingTimeProblem::residual(const BangBangControl& c, double* r, double* jac,
                                                 double* x_final) const {
  const int n = model_->num_states(), m = model_->num_controls(), K = c.num_switches();
  if (std::string why = check_control(c, m); !why.empty()) return failed(why, 0);
  const int q = jac != nullptr ? K : 0;
  ArcIntegrator integrator(*model_, p_.data(), q, options_);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n * (1 + q));
  std::copy(x0_.begin(), x0_.end(), y.data());
  double t = 0.0, h = 0.0;
  long steps = 0;
  std::string why;
  std::vector<double> f_before(n), f_after(n);
  for (int a = 0; a <= K; ++a) {
    const double end = a < K ? c.switch_times[a] : c.tau;
    if (!integrator.advance(t, end, c.arc(a), y, h, steps, why)) return failed(why, steps);
    if (a < K && q > 0) {  // the switch's column starts from the jump of f
      integrator.rhs(t, y.data(), c.arc(a), f_before.data());
      integrator.rhs(t, y.data(), c.arc(a + 1), f_after.data());
      for (int i = 0; i < n; ++i) y[n + a * n + i] = f_before[i] - f_after[i];
    }
  }
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(y[i])) return failed("the state is not finite at tau", steps);
  if (x_final != nullptr) std::copy(y.data(), y.data() + n, x_final);
  const int rows = num_residuals();
  for (int k = 0; k < rows; ++k) {
    const int i = rows_[k];
    r[k] = weights_[i] * (y[i] - target_[i]);
  }
  if (jac != nullptr) {
    integrator.rhs(c.tau, y.data(), c.arc(K), f_after.data());
    for (int k = 0; k < rows; ++k) {
      const int i = rows_[k];
      for (int s = 0; s < K; ++s) jac[k * (K + 1) + s] = weights_[i] * y[n + s * n + i];
      jac[k * (K + 1) + K] = weights_[i] * f_after[i];
    }
  }
  IntegrationStatus ok;
  ok.steps = steps;
  return ok;
}

IntegrationStatus SwitchingTimeProblem::transition(const BangBangControl& c, const std::vector<double>& times,
                                                   TransitionSamples& out) const {
  const int n = model_->num_states(), m = model_->num_controls(), K = c.num_switches();
  if (std::string why = check_control(c, m); !why.empty()) return failed(why, 0);
  ArcIntegrator integrator(*model_, p_.data(), n, options_);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(n * (1 + n));
  std::copy(x0_.begin(), x0_.end(), y.data());
  for (int i = 0; i < n; ++i) y[n + i * n + i] = 1.0;
  out.t.clear();
  out.x.clear();
  out.phi.clear();
  double t = 0.0, h = 0.0;
  long steps = 0;
  std::string why;
  std::size_t next = 0;
  for (int a = 0; a <= K; ++a) {
    const double end = a < K ? c.switch_times[a] : c.tau;
    // Samples strictly inside this arc (and, on the last arc, at τ itself).
    while (next < times.size() && (times[next] < end || (a == K && times[next] <= end))) {
      if (!integrator.advance(t, times[next], c.arc(a), y, h, steps, why)) return failed(why, steps);
      out.t.push_back(times[next]);
      out.x.insert(out.x.end(), y.data(), y.data() + n);
      out.phi.insert(out.phi.end(), y.data() + n, y.data() + n * (1 + n));
      ++next;
    }
    if (!integrator.advance(t, end, c.arc(a), y, h, steps, why)) return failed(why, steps);
  }
  IntegrationStatus ok;
  ok.steps = steps;
  return ok;
}

}  // namespace attain
