#include "engine/problems/identification_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

IdentificationProblem::IdentificationProblem(IdentificationProblemData d) : data_(std::move(d)) {
  if (!data_.model) throw InputError("identification: no model");
  const ModelInfo& info = data_.model->info();
  const int n = info.num_states();
  const std::string of_model = "model '" + info.name + "'";
  if (data_.parameters.empty()) data_.parameters = info.default_parameters();
  require_size("parameters", data_.parameters, info.num_parameters(), of_model + " parameters");
  // Fields as the identification spec names them, so that its reader can say where they are.
  require_size("problem.x0", data_.x0, n, of_model + " states");
  require_finite("problem.x0", data_.x0);
  if (data_.input.num_controls() != info.num_controls())
    throw InputError("the input has " + std::to_string(data_.input.num_controls()) + " controls, " + of_model +
                     " has " + std::to_string(info.num_controls()));
  Observations& o = data_.data;
  const std::size_t K = o.t.size();
  if (K == 0) throw InputError("the data hold no observation");
  if (o.y.size() != K * n)
    throw InputError("the data have " + std::to_string(o.y.size()) + " values for " + std::to_string(K) + " times of " +
                     std::to_string(n) + " states");
  require_finite("data times", o.t);
  require_finite("data values", o.y);
  for (std::size_t k = 0; k < K; ++k) {
    if (o.t[k] < 0.0) throw InputError("data time " + format_number(o.t[k]) + " is negative");
    if (k > 0 && !(o.t[k] > o.t[k - 1]))
      throw InputError("data times must increase: t = " + format_number(o.t[k]) + " follows " +
                       format_number(o.t[k - 1]) + " (row " + std::to_string(k + 1) + ")");
  }
  if (o.weights.empty()) o.weights.assign(n, 1.0);
  require_size("data.weights", o.weights, n, of_model + " states");
  require_finite("data.weights", o.weights);
  if (data_.estimated.empty()) throw InputError("estimate.names", "give at least one parameter to estimate");
  for (std::size_t j = 0; j < data_.estimated.size(); ++j) {
    const EstimatedParameter& e = data_.estimated[j];
    if (e.index < 0 || e.index >= info.num_parameters())
      throw InputError("estimate.names", of_model + " has no parameter '" + e.name + "'");
    for (std::size_t k = 0; k < j; ++k)
      if (data_.estimated[k].index == e.index)
        throw InputError("estimate.names", "parameter '" + e.name + "' is named twice");
    if (!std::isfinite(e.lower) || !std::isfinite(e.upper) || e.lower > e.upper)
      throw InputError("estimate.lower", "parameter '" + e.name + "' has lower bound " + format_number(e.lower) +
                                             " above its upper bound " + format_number(e.upper));
    if (e.scale == ParameterScale::kLog && e.lower <= 0.0)
      throw InputError("estimate.lower", "parameter '" + e.name +
                                             "' is on a log scale, so its lower bound must be positive (it is " +
                                             format_number(e.lower) + ")");
    indices_.push_back(e.index);
  }
  state_w_ = o.weights;
  if (o.noise.kind == NoiseKind::kGaussian) {
    require_size("noise.sigma", o.noise.sigma, n, of_model + " states");
    for (int i = 0; i < n; ++i) {
      const double sigma = o.noise.sigma[static_cast<std::size_t>(i)];
      if (!std::isfinite(sigma) || sigma <= 0.0)
        throw InputError("noise.sigma[" + std::to_string(i) + "]",
                         format_number(sigma) + " must be a positive, finite standard deviation");
      const double w = o.weights[static_cast<std::size_t>(i)];
      if (w != 0.0 && w != 1.0)
        throw InputError("data.weights[" + std::to_string(i) + "]",
                         format_number(w) +
                             ": with Gaussian noise the weights only say which states are observed "
                             "(1) or not (0); sigma scales the residuals");
      if (w == 0.0) continue;
      state_w_[static_cast<std::size_t>(i)] = 1.0 / sigma;
      cost_offset_ += static_cast<double>(K) * std::log(std::sqrt(2.0 * M_PI) * sigma);
    }
    if (o.integral)
      throw InputError("data.form",
                       "'integral' weighs samples by their spacing, which a likelihood does not; "
                       "use form = \"sum\" with Gaussian noise");
  }
  sqrt_w_.assign(K, 1.0);
  if (o.integral && K > 1)
    for (std::size_t k = 0; k < K; ++k) {
      const double left = k > 0 ? o.t[k] - o.t[k - 1] : 0.0;
      const double right = k + 1 < K ? o.t[k + 1] - o.t[k] : 0.0;
      sqrt_w_[k] = std::sqrt(0.5 * (left + right));
    }
}

std::vector<double> IdentificationProblem::theta_lower() const {
  std::vector<double> v;
  for (const auto& e : data_.estimated) v.push_back(e.scale == ParameterScale::kLog ? std::log(e.lower) : e.lower);
  return v;
}

std::vector<double> IdentificationProblem::theta_upper() const {
  std::vector<double> v;
  for (const auto& e : data_.estimated) v.push_back(e.scale == ParameterScale::kLog ? std::log(e.upper) : e.upper);
  return v;
}

std::vector<double> IdentificationProblem::alpha_from_theta(const std::vector<double>& theta) const {
  std::vector<double> a(theta.size());
  for (std::size_t j = 0; j < theta.size(); ++j)
    a[j] = data_.estimated[j].scale == ParameterScale::kLog ? std::exp(theta[j]) : theta[j];
  return a;
}

std::vector<double> IdentificationProblem::theta_from_alpha(const std::vector<double>& alpha) const {
  std::vector<double> t(alpha.size());
  for (std::size_t j = 0; j < alpha.size(); ++j)
    t[j] = data_.estimated[j].scale == ParameterScale::kLog ? std::log(alpha[j]) : alpha[j];
  return t;
}

std::vector<double> IdentificationProblem::full_parameters(const std::vector<double>& alpha) const {
  std::vector<double> p = data_.parameters;
  for (std::size_t j = 0; j < alpha.size(); ++j) p[indices_[j]] = alpha[j];
  return p;
}

std::unique_ptr<SensitivityIntegrator> IdentificationProblem::make_integrator() const {
  return make_sensitivity_integrator(data_.model.dynamics(), indices_, data_.cvodes);
}

double IdentificationProblem::residuals(const double* theta, double* r, double* S, SensitivityIntegrator& integrator,
                                        std::string* why) const {
  const int n = num_states(), q = num_parameters();
  const std::size_t K = data_.data.t.size();
  const std::vector<double> alpha = alpha_from_theta(std::vector<double>(theta, theta + q));
  const std::vector<double> p = full_parameters(alpha);
  thread_local std::vector<double> x, sens;
  x.resize(K * n);
  if (S != nullptr) sens.resize(K * n * q);
  IntegrationStatus st;
  try {
    st = integrator.integrate(p.data(), data_.x0.data(), data_.input, data_.data.t, x.data(),
                              S != nullptr ? sens.data() : nullptr);
  } catch (const std::exception& e) {
    st.ok = false;
    st.message = e.what();
  }
  if (!st.ok) {
    if (why != nullptr) *why = st.message;
    return std::numeric_limits<double>::infinity();
  }
  double J = 0.0;
  for (std::size_t k = 0; k < K; ++k)
    for (int i = 0; i < n; ++i) {
      const double w = sqrt_w_[k] * state_w_[i];
      const std::size_t row = k * n + i;
      r[row] = w * (x[row] - data_.data.y[row]);
      J += 0.5 * r[row] * r[row];
      if (S != nullptr)
        for (int j = 0; j < q; ++j) {
          // ∂α/∂θ = α on a log scale.
          const double chain = data_.estimated[j].scale == ParameterScale::kLog ? alpha[j] : 1.0;
          S[row * q + j] = w * sens[row * q + j] * chain;
        }
    }
  return std::isfinite(J) ? J : std::numeric_limits<double>::infinity();
}

std::vector<double> synthesize_observations(const IdentificationProblemData& setup,
                                            const std::vector<double>& parameters, const std::vector<double>& times,
                                            const std::vector<double>& sigma, std::uint64_t seed) {
  const int n = setup.model->num_states();
  const std::string of_model = "model '" + setup.model->name() + "'";
  require_size("problem.x0", setup.x0, n, of_model + " states");
  require_finite("problem.x0", setup.x0);
  require_size("parameters", parameters, setup.model->num_parameters(), of_model + " parameters");
  if (setup.input.num_controls() != setup.model->num_controls())
    throw InputError("input", "gives " + std::to_string(setup.input.num_controls()) + " controls; " + of_model +
                                  " has " + std::to_string(setup.model->num_controls()));
  // Independent of the fit's integrator and six orders tighter (CVODES BDF at
  // rtol 1e-14, atol 1e-6 of the fit's): the data are the model's solution, not the
  // fit's own discrete approximation of it, so a noise-free fit's J* sits at the level
  // the fit's tolerance allows rather than at round-off, and an estimate refined at
  // rtol 1e-12 (sweeps/identification/refined_estimate.hpp) is limited by neither: at
  // rtol 1e-12 here, BDF's global error (some 10× its rtol) held the budworm's β to
  // 2.4e-8 of the truth, at 1e-14 to 3e-10.
  CvodesOptions synthesis;
  synthesis.dopri5 = false;
  synthesis.bdf = true;
  synthesis.newton = true;
  synthesis.rtol = kSynthesisRtol;
  synthesis.atol = std::min(setup.cvodes.atol, 1e-10) * 1e-6;
  synthesis.max_steps = std::max(setup.cvodes.max_steps, 1000000L);
  CvodesSensitivityIntegrator integrator(setup.model.dynamics(), {}, synthesis);
  std::vector<double> y(times.size() * n);
  const IntegrationStatus st =
      integrator.integrate(parameters.data(), setup.x0.data(), setup.input, times, y.data(), nullptr);
  if (!st.ok) throw InputError("synthesising the data failed: " + st.message);
  if (!sigma.empty()) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t k = 0; k < times.size(); ++k)
      for (int i = 0; i < n; ++i) y[k * n + i] += sigma[i] * normal(rng);
  }
  return y;
}

}  // namespace attain
