#include "engine/integrators/dopri5_sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/errors.hpp"
#include "engine/integrators/dopri5_tableau.hpp"

namespace attain {

namespace {

using namespace dopri5;  // the pair's coefficients (dopri5_tableau.hpp)

bool all_finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

}  // namespace

std::unique_ptr<SensitivityIntegrator> make_sensitivity_integrator(DynamicsPtr model, std::vector<int> sens_params,
                                                                   const CvodesOptions& options) {
  if (options.dopri5)
    return std::make_unique<Dopri5SensitivityIntegrator>(std::move(model), std::move(sens_params), options);
  return std::make_unique<CvodesSensitivityIntegrator>(std::move(model), std::move(sens_params), options);
}

Dopri5SensitivityIntegrator::Dopri5SensitivityIntegrator(DynamicsPtr model, std::vector<int> sens_params,
                                                         CvodesOptions options)
    : model_(std::move(model)), sens_(std::move(sens_params)), options_(options) {
  n_ = model_->num_states();
  m_ = model_->num_controls();
  np_ = model_->num_parameters();
  q_ = static_cast<int>(sens_.size());
  for (int j : sens_)
    ATTAIN_ASSERT(is_initial_state_direction(j) ? initial_state_of(j) < n_ : j < np_,
                  "Dopri5SensitivityIntegrator: sensitivity direction out of range");
  const int full = n_ * (1 + q_);
  u_.assign(std::max(m_, 1), 0.0);
  fx_.resize(static_cast<std::size_t>(n_) * n_);
  fp_.resize(static_cast<std::size_t>(n_) * std::max(np_, 1));
  dx_.resize(n_);
  for (auto* v : {&z_, &z_new_, &err_, &stage_, &r1_, &r2_, &r3_, &r4_, &r5_}) v->resize(full);
  k_.assign(7, std::vector<double>(full));
}

bool Dopri5SensitivityIntegrator::derivative(double t, const double* z, double* dz) {
  if (!piecewise_) input_->eval(t, u_.data());
  if (!with_sens_) {
    model_->rhs(t, z, u_.data(), p_, dz);
    return all_finite(dz, n_);
  }
  model_->rhs_parameter_jacobian(t, z, u_.data(), p_, dz, fx_.data(), fp_.data());
  const int n = n_;
  for (int j = 0; j < q_; ++j) {
    const double* sj = z + n * (1 + j);
    const int d = sens_[j];
    const double* fpj = is_initial_state_direction(d) ? nullptr : fp_.data() + static_cast<std::size_t>(n) * d;
    double* out = dz + n * (1 + j);
    for (int i = 0; i < n; ++i) {
      double acc = fpj != nullptr ? fpj[i] : 0.0;
      for (int k = 0; k < n; ++k) acc += fx_[i + n * k] * sj[k];
      out[i] = acc;
    }
  }
  return all_finite(dz, size_);
}

// Hairer's norm: the RMS of the error estimate, each component over atol + rtol·max(|z|, |z_new|),
// over the states alone (the header says why the sensitivities are left out).
double Dopri5SensitivityIntegrator::error_norm(const double* z_old, const double* z_new, const double* err) const {
  double sum = 0.0;
  for (int i = 0; i < n_; ++i) {
    const double sc = options_.atol + options_.rtol * std::max(std::abs(z_old[i]), std::abs(z_new[i]));
    const double e = err[i] / sc;
    sum += e * e;
  }
  return std::sqrt(sum / n_);
}

IntegrationStatus Dopri5SensitivityIntegrator::integrate(const double* p, const double* x0, const InputSignal& input,
                                                         const std::vector<double>& times, double* x, double* sens) {
  IntegrationStatus status;
  p_ = p;
  input_ = &input;
  piecewise_ = input.is_piecewise_constant();
  with_sens_ = sens != nullptr && q_ > 0;
  size_ = with_sens_ ? n_ * (1 + q_) : n_;
  const int N = size_, n = n_;
  std::fill(z_.begin(), z_.end(), 0.0);
  std::copy_n(x0, n, z_.begin());
  if (with_sens_)
    for (int j = 0; j < q_; ++j)
      if (is_initial_state_direction(sens_[j])) z_[n * (1 + j) + initial_state_of(sens_[j])] = 1.0;
  input.breakpoints_into(stops_);
  const std::vector<double>& stops = stops_;
  const double t_end = times.empty() ? 0.0 : times.back();
  auto fail = [&](const std::string& why) {
    status.ok = false;
    status.message = why;
    return status;
  };
  auto write_output = [&](std::size_t k, const double* zk) {
    std::copy_n(zk, n, x + k * n);
    if (with_sens_)
      for (int j = 0; j < q_; ++j)
        for (int i = 0; i < n; ++i) sens[(k * n + i) * q_ + j] = zk[n * (1 + j) + i];
  };

  std::size_t next = 0;  // the next output
  double t = 0.0;
  for (; next < times.size() && times[next] <= 0.0; ++next) write_output(next, z_.data());
  int segment = 0;
  while (segment < static_cast<int>(stops.size()) && stops[segment] <= 0.0) ++segment;
  double h = 0.0;
  long steps = 0;
  // Each segment between the input's jumps is a fresh start (FSAL and step size restart).
  while (next < times.size()) {
    const double seg_end = std::min(segment < static_cast<int>(stops.size()) ? stops[segment] : t_end, t_end);
    if (piecewise_) input.segment_value(segment, u_.data());
    if (!derivative(t, z_.data(), k_[0].data()))
      return fail(steps == 0 ? "the model's right-hand side is not finite at the initial state: the parameters lie "
                               "outside the model's domain"
                             : "the model's right-hand side is not finite at t = " + std::to_string(t));
    // Initial step (Hairer's heuristic, first part): the step that moves x by 1 % of its scale
    // (the states alone, as in the error norm).
    {
      double d0 = 0.0, d1n = 0.0;
      for (int i = 0; i < n; ++i) {
        const double sc = options_.atol + options_.rtol * std::abs(z_[i]);
        d0 += (z_[i] / sc) * (z_[i] / sc);
        d1n += (k_[0][i] / sc) * (k_[0][i] / sc);
      }
      d0 = std::sqrt(d0 / n);
      d1n = std::sqrt(d1n / n);
      h = (d0 < 1e-5 || d1n < 1e-5) ? 1e-6 : 0.01 * d0 / d1n;
      h = std::min(h, seg_end - t);
    }
    while (t < seg_end) {
      if (++steps > options_.max_steps)
        return fail("the integration needs more than the allowed " + std::to_string(options_.max_steps) +
                    " steps before t = " + std::to_string(t) + " (stiff, or heading into a singularity)");
      const bool last = t + h >= seg_end * (1.0 - 4e-16);
      if (last) h = seg_end - t;
      const std::vector<double>& k1 = k_[0];
      std::vector<double>&k2 = k_[1], &k3 = k_[2], &k4 = k_[3], &k5 = k_[4], &k6 = k_[5], &k7 = k_[6];
      bool finite = true;
      for (int i = 0; i < N; ++i) stage_[i] = z_[i] + h * a21 * k1[i];
      finite = finite && derivative(t + c2 * h, stage_.data(), k2.data());
      for (int i = 0; finite && i < N; ++i) stage_[i] = z_[i] + h * (a31 * k1[i] + a32 * k2[i]);
      finite = finite && derivative(t + c3 * h, stage_.data(), k3.data());
      for (int i = 0; finite && i < N; ++i) stage_[i] = z_[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
      finite = finite && derivative(t + c4 * h, stage_.data(), k4.data());
      for (int i = 0; finite && i < N; ++i)
        stage_[i] = z_[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
      finite = finite && derivative(t + c5 * h, stage_.data(), k5.data());
      for (int i = 0; finite && i < N; ++i)
        stage_[i] = z_[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
      finite = finite && derivative(t + h, stage_.data(), k6.data());
      for (int i = 0; finite && i < N; ++i)
        z_new_[i] = z_[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
      finite = finite && derivative(t + h, z_new_.data(), k7.data());
      double err = INFINITY;
      if (finite) {
        for (int i = 0; i < N; ++i)
          err_[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
        err = error_norm(z_.data(), z_new_.data(), err_.data());
      }
      if (!(err <= 1.0)) {  // rejected (a non-finite stage too): a smaller step
        const double shrink = std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.25;
        h *= shrink;
        if (!(h > 1e-14 * std::max(1.0, std::abs(t))))
          return fail(finite ? "the step size fell below rounding at t = " + std::to_string(t)
                             : "the model's right-hand side stays non-finite near t = " + std::to_string(t));
        continue;
      }
      // Accepted: the outputs inside (t, t + h] from the dense output, then on.
      const double t_new = last ? seg_end : t + h;
      if (next < times.size() && times[next] <= t_new) {
        for (int i = 0; i < N; ++i) {
          r1_[i] = z_[i];
          r2_[i] = z_new_[i] - z_[i];
          r3_[i] = h * k1[i] - r2_[i];
          r4_[i] = r2_[i] - h * k7[i] - r3_[i];
          r5_[i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
        }
        for (; next < times.size() && times[next] <= t_new; ++next) {
          ATTAIN_ASSERT(next == 0 || times[next] >= times[next - 1], "output times must be increasing");
          if (times[next] == t_new) {
            write_output(next, z_new_.data());
            continue;
          }
          const double s = (times[next] - t) / h, s1 = 1.0 - s;
          for (int i = 0; i < N; ++i) stage_[i] = r1_[i] + s * (r2_[i] + s1 * (r3_[i] + s * (r4_[i] + s1 * r5_[i])));
          write_output(next, stage_.data());
        }
      }
      t = t_new;
      std::swap(z_, z_new_);
      std::swap(k_[0], k_[6]);  // first same as last
      const double grow = err > 0.0 ? std::min(10.0, 0.9 * std::pow(err, -0.2)) : 10.0;
      h *= std::max(grow, 0.2);
    }
    if (!all_finite(z_.data(), n)) return fail("the state is not finite at t = " + std::to_string(t));
    ++segment;
  }
  status.steps = steps;
  return status;
}

}  // namespace attain
