#include "engine/problems/identification_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

const char* to_string(Transformation t) {
  switch (t) {
    case Transformation::kLinear:
      return "lin";
    case Transformation::kLog:
      return "log";
    case Transformation::kLog10:
      return "log10";
  }
  return "?";
}

const char* to_string(NoiseKind kind) {
  switch (kind) {
    case NoiseKind::kLeastSquares:
      return "least_squares";
    case NoiseKind::kGaussian:
      return "gaussian";
    case NoiseKind::kLaplace:
      return "laplace";
  }
  return "?";
}

namespace {

// A field of experiment e as the spec names it: the one-experiment spec's tables
// ("problem.x0", "data.weights"), or the study's "experiment[e].…".
std::string field_of(const IdentificationProblemData& d, std::size_t e, const std::string& table,
                     const std::string& key) {
  if (d.experiments.size() == 1 && d.experiments[0].name.empty())
    return table == "problem" && key != "x0" ? key : table + "." + key;  // [parameters], [input]
  const std::string in = table == "problem" ? "" : table + ".";
  return "experiment[" + std::to_string(e) + "]." + in + key;
}

const char* quantity_word(EstimatedQuantity q) {
  switch (q) {
    case EstimatedQuantity::kParameter:
      return "parameter";
    case EstimatedQuantity::kInitialState:
      return "initial state";
    case EstimatedQuantity::kNoiseSigma:
      return "noise sigma of observable";
    case EstimatedQuantity::kObservationParameter:
      return "observable parameter";
  }
  return "?";
}

}  // namespace

IdentificationProblem::IdentificationProblem(IdentificationProblemData d) : data_(std::move(d)) {
  if (!data_.model) throw InputError("identification: no model");
  const ModelInfo& info = data_.model->info();
  const int n = info.num_states();
  const std::string of_model = "model '" + info.name + "'";
  if (data_.parameters.empty()) data_.parameters = info.default_parameters();
  require_size("parameters", data_.parameters, info.num_parameters(), of_model + " parameters");
  if (data_.experiments.empty()) throw InputError("experiment", "the study has no experiment");
  const int E = num_experiments();
  const ObservationFunction* h = data_.observation.get();
  const int ny = data_.num_observables();
  const int nq = h != nullptr ? h->num_parameters() : 0;
  const std::string observables_word = h != nullptr ? " observables" : " states";
  if (data_.observation_parameters.empty() && h != nullptr)
    for (const Parameter& q : h->parameters()) data_.observation_parameters.push_back(q.default_value);
  require_size("observable_parameters", data_.observation_parameters, nq, "the observables' parameters");
  require_finite("observable_parameters", data_.observation_parameters);

  // The estimated parameters first: what each is, and that no two are the same unknown.
  if (data_.estimated.empty()) throw InputError("estimate.names", "give at least one parameter to estimate");
  for (std::size_t j = 0; j < data_.estimated.size(); ++j) {
    const EstimatedParameter& e = data_.estimated[j];
    const std::vector<EstimatedTarget> targets = e.targets();
    for (std::size_t a = 0; a < targets.size(); ++a) {
      const EstimatedTarget& t = targets[a];
      const int range = t.quantity == EstimatedQuantity::kParameter              ? info.num_parameters()
                        : t.quantity == EstimatedQuantity::kInitialState         ? n
                        : t.quantity == EstimatedQuantity::kObservationParameter ? nq
                                                                                 : ny;
      if (t.index < 0 || t.index >= range)
        throw InputError("estimate.names", of_model + " has no " + quantity_word(t.quantity) + " for '" + e.name + "'");
      if (t.experiment < -1 || t.experiment >= E)
        throw InputError("estimate.names", "'" + e.name + "' belongs to experiment " + std::to_string(t.experiment) +
                                               "; the study has " + std::to_string(E));
      const auto same = [&](const EstimatedTarget& o) {
        return o.quantity == t.quantity && o.index == t.index &&
               (o.experiment == t.experiment || o.experiment == -1 || t.experiment == -1);
      };
      for (std::size_t b = 0; b < a; ++b)
        if (same(targets[b]))
          throw InputError("estimate.names", "'" + e.name + "' names the same unknown twice in one experiment");
      for (std::size_t k = 0; k < j; ++k) {
        const EstimatedParameter& o = data_.estimated[k];
        for (const EstimatedTarget& ot : o.targets())
          if (same(ot))
            throw InputError("estimate.names", o.name == e.name ? "parameter '" + e.name + "' is named twice"
                                                                : "'" + o.name + "' and '" + e.name +
                                                                      "' estimate the same unknown in one experiment");
      }
    }
    if (!std::isfinite(e.lower) || !std::isfinite(e.upper) || e.lower > e.upper)
      throw InputError("estimate.lower", "parameter '" + e.name + "' has lower bound " + format_number(e.lower) +
                                             " above its upper bound " + format_number(e.upper));
    if (e.scale == ParameterScale::kLog && e.lower <= 0.0)
      throw InputError("estimate.lower", "parameter '" + e.name +
                                             "' is on a log scale, so its lower bound must be positive (it is " +
                                             format_number(e.lower) + ")");
    if (e.is_noise_level() && !(e.lower > 0.0))
      throw InputError("estimate.lower", "'" + e.name +
                                             "' is a standard deviation, so its lower bound must be "
                                             "positive (it is " +
                                             format_number(e.lower) + ")");
  }

  layout_.resize(E);
  int row = 0;
  double log_jacobian = 0.0;  // Σ ln T'(y)⁻¹ over the values observed on a log scale
  std::vector<double> sigma_samples(data_.estimated.size(), 0.0);
  for (int ex = 0; ex < E; ++ex) {
    Experiment& x = data_.experiments[ex];
    ExperimentLayout& L = layout_[ex];
    const auto field = [&](const std::string& table, const std::string& key) {
      return field_of(data_, ex, table, key);
    };
    if (x.parameters.empty()) x.parameters = data_.parameters;
    require_size(field("problem", "parameters"), x.parameters, info.num_parameters(), of_model + " parameters");
    if (x.observation_parameters.empty()) x.observation_parameters = data_.observation_parameters;
    require_size(field("problem", "observable_parameters"), x.observation_parameters, nq,
                 "the observables' parameters");
    require_finite(field("problem", "observable_parameters"), x.observation_parameters);
    require_size(field("problem", "x0"), x.x0, n, of_model + " states");
    require_finite(field("problem", "x0"), x.x0);
    if (x.input.num_controls() != info.num_controls())
      throw InputError(field("problem", "input"), "gives " + std::to_string(x.input.num_controls()) + " controls, " +
                                                      of_model + " has " + std::to_string(info.num_controls()));
    // "the data have …", "data times must increase": an experiment of a study named in each.
    const std::string of_data = E == 1 ? "the data" : "the data of experiment '" + x.name + "'";
    const std::string data_word = E == 1 ? "data" : "experiment '" + x.name + "': data";
    Observations& o = x.data;
    if (o.noise.kind != data_.noise_kind())
      throw InputError("noise.model", "the experiments of a study share one noise model (experiment '" + x.name +
                                          "' has another than the first)");
    const std::size_t K = o.t.size();
    if (K == 0) throw InputError(of_data + " hold no observation");
    if (o.y.size() != K * ny)
      throw InputError(of_data + " have " + std::to_string(o.y.size()) + " values for " + std::to_string(K) +
                       " times of " + std::to_string(ny) + observables_word);
    require_finite(data_word + " times", o.t);
    // NaN is a missing value; an infinite one is not a datum.
    for (std::size_t v = 0; v < o.y.size(); ++v)
      if (std::isinf(o.y[v]))
        throw InputError(data_word + " values[" + std::to_string(v) + "]",
                         format_number(o.y[v]) + " is not a finite number (a missing value is NaN)");
    for (std::size_t k = 0; k < K; ++k) {
      if (o.t[k] < 0.0) throw InputError(data_word + " time " + format_number(o.t[k]) + " is negative");
      if (k > 0 && !(o.t[k] > o.t[k - 1]))
        throw InputError(data_word + " times must increase: t = " + format_number(o.t[k]) + " follows " +
                         format_number(o.t[k - 1]) + " (row " + std::to_string(k + 1) + ")");
    }
    if (o.weights.empty()) o.weights.assign(ny, 1.0);
    require_size(field("data", "weights"), o.weights, ny, h != nullptr ? "the observables" : of_model + " states");
    require_finite(field("data", "weights"), o.weights);

    // A column may have several directions (an unknown of several places): S sums them.
    for (std::size_t j = 0; j < data_.estimated.size(); ++j)
      for (const EstimatedTarget& t : data_.estimated[j].targets()) {
        if ((t.experiment >= 0 && t.experiment != ex) || t.quantity == EstimatedQuantity::kNoiseSigma) continue;
        if (h != nullptr && t.quantity != EstimatedQuantity::kInitialState)
          L.direct.push_back({static_cast<int>(j), t.index, t.quantity == EstimatedQuantity::kObservationParameter});
        if (t.quantity == EstimatedQuantity::kObservationParameter) continue;
        L.columns.push_back(static_cast<int>(j));
        L.directions.push_back(t.quantity == EstimatedQuantity::kParameter ? t.index
                                                                           : initial_state_direction(t.index));
      }
    // Each observable's transformation, and the values it observes (weight ≠ 0, not missing).
    L.transformation = o.noise.transformation;
    if (L.transformation.empty()) L.transformation.assign(ny, Transformation::kLinear);
    if (static_cast<int>(L.transformation.size()) != ny)
      throw InputError("noise.transformation", "has " + std::to_string(L.transformation.size()) + " entries; " +
                                                   (h != nullptr ? "the study has " : of_model + " has ") +
                                                   std::to_string(ny) + observables_word);
    std::vector<double> present(ny, 0.0);
    for (std::size_t k = 0; k < K; ++k)
      for (int i = 0; i < ny; ++i) {
        const double y = o.y[k * ny + i];
        if (o.weights[static_cast<std::size_t>(i)] == 0.0 || std::isnan(y)) continue;
        const Transformation tr = L.transformation[i];
        if (tr != Transformation::kLinear && !(y > 0.0))
          throw InputError(data_word + " values[" + std::to_string(k * ny + i) + "]",
                           format_number(y) + " (" + data_.observables()[i].name + ", row " + std::to_string(k + 1) +
                               ") is not positive, so it has no " + to_string(tr) +
                               " (noise.transformation); a missing value is NaN");
        L.entries.push_back({static_cast<int>(k), i,
                             tr == Transformation::kLog     ? std::log(y)
                             : tr == Transformation::kLog10 ? std::log10(y)
                                                            : y});
        present[i] += 1.0;
        // A likelihood of the data, not of T(y): −ln p(y) = −ln p(T(y)) − ln T'(y), which adds
        // ln y (log) or ln(y ln 10) (log10), as PEtab's log-normal likelihoods have it.
        if (is_likelihood(o.noise.kind) && tr != Transformation::kLinear)
          log_jacobian += tr == Transformation::kLog ? std::log(y) : std::log(y * M_LN10);
      }
    L.state_w = o.weights;
    L.sigma_of.assign(ny, -1);
    const bool laplace = o.noise.kind == NoiseKind::kLaplace;
    if (is_likelihood(o.noise.kind)) {
      require_size("noise.sigma", o.noise.sigma, ny, h != nullptr ? "the observables" : of_model + " states");
      for (int i = 0; i < ny; ++i) {
        const double w = o.weights[static_cast<std::size_t>(i)];
        if (w != 0.0 && w != 1.0)
          throw InputError(field("data", "weights") + "[" + std::to_string(i) + "]",
                           format_number(w) + ": with a noise model the weights only say which" + observables_word +
                               " are observed "
                               "(1) or not (0); sigma scales the residuals");
        if (w == 0.0) continue;
        for (std::size_t j = 0; j < data_.estimated.size(); ++j)
          for (const EstimatedTarget& t : data_.estimated[j].targets())
            if (t.quantity == EstimatedQuantity::kNoiseSigma && t.index == i &&
                (t.experiment < 0 || t.experiment == ex))
              L.sigma_of[i] = static_cast<int>(j);
        if (L.sigma_of[i] >= 0) {
          sigma_samples[L.sigma_of[i]] += present[i];
          continue;
        }
        const double sigma = o.noise.sigma[static_cast<std::size_t>(i)];
        if (!std::isfinite(sigma) || sigma <= 0.0)
          throw InputError("noise.sigma[" + std::to_string(i) + "]",
                           format_number(sigma) + " must be a positive, finite standard deviation");
        L.state_w[static_cast<std::size_t>(i)] = 1.0 / sigma;
        cost_offset_ += present[i] * std::log((laplace ? 2.0 : std::sqrt(2.0 * M_PI)) * sigma);
      }
      if (o.integral)
        throw InputError(field("data", "form"),
                         "'integral' weighs samples by their spacing, which a likelihood does not; "
                         "use form = \"sum\" with a noise model");
    }
    if (o.integral && std::any_of(o.y.begin(), o.y.end(), [](double v) { return std::isnan(v); }))
      throw InputError(field("data", "form"),
                       "'integral' weighs each sample by the time around it, which a missing value (NaN) leaves "
                       "without a datum; use form = \"sum\"");
    L.sqrt_w.assign(K, 1.0);
    if (o.integral && K > 1)
      for (std::size_t k = 0; k < K; ++k) {
        const double left = k > 0 ? o.t[k] - o.t[k - 1] : 0.0;
        const double right = k + 1 < K ? o.t[k + 1] - o.t[k] : 0.0;
        L.sqrt_w[k] = std::sqrt(0.5 * (left + right));
      }
    if (L.entries.empty())
      throw InputError(field("data", "weights"),
                       of_data + " observe nothing: every weight is 0, or every observed value is missing (NaN)");
    L.first_row = row;
    L.rows = static_cast<int>(L.entries.size());
    row += L.rows;
  }
  for (std::size_t j = 0; j < data_.estimated.size(); ++j) {
    const EstimatedParameter& e = data_.estimated[j];
    if (!e.is_noise_level()) continue;
    if (sigma_samples[j] == 0.0)
      throw InputError("estimate.names", "'" + e.name +
                                             "' is the noise of an observable no experiment observes with a noise "
                                             "model ([noise] model = \"gaussian\" or \"laplace\", and its weight 1)");
    // ½ρ² = K ln(σ/σ_lo) + K: −ln L's K ln(√(2π) σ) (Laplace: K ln(2b)) less the constant
    // K ln(√(2π) σ_lo) − K.
    const double K = sigma_samples[j];
    sigma_rows_.push_back({static_cast<int>(j), row++, K, e.lower});
    const double norm = data_.noise_kind() == NoiseKind::kLaplace ? 2.0 : std::sqrt(2.0 * M_PI);
    cost_offset_ += K * std::log(norm * e.lower) - K;
  }
  cost_offset_ += log_jacobian;
  num_residuals_ = row;
}

bool IdentificationProblem::acts_on(int j, int e) const {
  for (const EstimatedTarget& t : data_.estimated[static_cast<std::size_t>(j)].targets())
    if (t.experiment < 0 || t.experiment == e) return true;
  return false;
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

std::vector<double> IdentificationProblem::with_estimates(std::vector<double> values, EstimatedQuantity quantity,
                                                          const std::vector<double>& alpha, int e) const {
  for (std::size_t j = 0; j < alpha.size(); ++j)
    for (const EstimatedTarget& t : data_.estimated[j].targets())
      if (t.quantity == quantity && (t.experiment < 0 || t.experiment == e))
        values[static_cast<std::size_t>(t.index)] = alpha[j];
  return values;
}

std::vector<double> IdentificationProblem::full_parameters(const std::vector<double>& alpha, int e) const {
  return with_estimates(data_.experiments[static_cast<std::size_t>(e)].parameters, EstimatedQuantity::kParameter, alpha,
                        e);
}

std::vector<double> IdentificationProblem::initial_state(const std::vector<double>& alpha, int e) const {
  return with_estimates(data_.experiments[static_cast<std::size_t>(e)].x0, EstimatedQuantity::kInitialState, alpha, e);
}

std::vector<double> IdentificationProblem::observation_parameters(const std::vector<double>& alpha, int e) const {
  return with_estimates(data_.experiments[static_cast<std::size_t>(e)].observation_parameters,
                        EstimatedQuantity::kObservationParameter, alpha, e);
}

std::unique_ptr<IdentificationWorkspace> IdentificationProblem::make_workspace() const {
  auto w = std::make_unique<IdentificationWorkspace>();
  for (const ExperimentLayout& L : layout_)
    w->integrators.push_back(make_sensitivity_integrator(data_.model.dynamics(), L.directions, data_.cvodes));
  return w;
}

double IdentificationProblem::residuals(const double* theta, double* r, double* S, IdentificationWorkspace& w,
                                        std::string* why) const {
  const int n = num_states(), q = num_parameters();
  const ObservationFunction* h = data_.observation.get();
  const std::vector<double> alpha = alpha_from_theta(std::vector<double>(theta, theta + q));
  // ∂α/∂θ: α on a log scale, 1 on a linear one.
  std::vector<double> chain(q);
  for (int j = 0; j < q; ++j) chain[j] = data_.estimated[j].scale == ParameterScale::kLog ? alpha[j] : 1.0;
  if (S != nullptr) std::fill(S, S + static_cast<std::size_t>(num_residuals_) * q, 0.0);
  double J = 0.0;
  for (int ex = 0; ex < num_experiments(); ++ex) {
    const Experiment& x = data_.experiments[ex];
    const ExperimentLayout& L = layout_[ex];
    const std::size_t K = x.data.t.size();
    const int qe = static_cast<int>(L.columns.size());
    w.p = full_parameters(alpha, ex);
    w.x0 = initial_state(alpha, ex);
    if (h != nullptr) {
      w.q = observation_parameters(alpha, ex);
      w.hx.resize(n);
      w.hp.resize(w.p.size());
      w.hq.resize(w.q.size());
    }
    w.x.resize(K * n);
    if (S != nullptr) w.sens.resize(K * n * qe);
    IntegrationStatus st;
    try {
      st = w.integrators[ex]->integrate(w.p.data(), w.x0.data(), x.input, x.data.t, w.x.data(),
                                        S != nullptr ? w.sens.data() : nullptr);
    } catch (const std::exception& e) {
      st.ok = false;
      st.message = e.what();
    }
    if (!st.ok) {
      if (why != nullptr) *why = num_experiments() == 1 ? st.message : "experiment '" + x.name + "': " + st.message;
      return std::numeric_limits<double>::infinity();
    }
    const bool laplace = x.data.noise.kind == NoiseKind::kLaplace;
    for (std::size_t row_in = 0; row_in < L.entries.size(); ++row_in) {
      const ExperimentLayout::Entry& en = L.entries[row_in];
      const int i = en.i;
      const int sigma = L.sigma_of[i];
      const double w_i = sigma >= 0 ? 1.0 / alpha[sigma] : L.state_w[i];
      const double scale = L.sqrt_w[en.k] * w_i;
      const std::size_t row = L.first_row + row_in;
      // The observable: the state itself, or h(t_k, x(t_k), p, q) with its gradients.
      const std::size_t local = static_cast<std::size_t>(en.k) * n;
      const double xv = h == nullptr ? w.x[local + i]
                                     : h->evaluate(i, x.data.t[en.k], w.x.data() + local, w.p.data(), w.q.data(),
                                                   S != nullptr ? w.hx.data() : nullptr, w.hp.data(), w.hq.data());
      // e = T(y) − T(datum), and dT/dy (an observable at or below 0 on a log scale: NaN, a
      // failed evaluation).
      const Transformation tr = L.transformation[i];
      const double tx = tr == Transformation::kLog ? std::log(xv) : tr == Transformation::kLog10 ? std::log10(xv) : xv;
      const double dt_dx = tr == Transformation::kLog     ? 1.0 / xv
                           : tr == Transformation::kLog10 ? 1.0 / (xv * M_LN10)
                                                          : 1.0;
      const double e = tx - en.ty;
      // Gaussian and least squares: r = scale·e, ∂r/∂e = scale. Laplace: r = √(2|e|/b),
      // ∂r/∂e = sign(e)/(b r), r held above 1e-75 there so that S's squares stay finite.
      const double rr = laplace ? std::sqrt(2.0 * std::abs(e) * w_i) : scale * e;
      r[row] = rr;
      J += 0.5 * rr * rr;
      if (S == nullptr) continue;
      const double dr_de = !laplace ? scale : e == 0.0 ? 0.0 : std::copysign(w_i / std::max(rr, 1e-75), e);
      const double dr_dx = dr_de * dt_dx;
      double* S_row = S + row * q;
      if (h == nullptr) {
        const double* s_local = w.sens.data() + (local + i) * qe;
        for (int c = 0; c < qe; ++c) {
          const int j = L.columns[c];
          S_row[j] += dr_dx * s_local[c] * chain[j];
        }
      } else {
        // ∂h/∂θ = ∂h/∂x ∂x/∂θ, plus ∂h/∂p or ∂h/∂q for the parameters h reads directly.
        const double* s_k = w.sens.data() + local * qe;
        for (int c = 0; c < qe; ++c) {
          double dy = 0.0;
          for (int s_i = 0; s_i < n; ++s_i) dy += w.hx[s_i] * s_k[s_i * qe + c];
          const int j = L.columns[c];
          S_row[j] += dr_dx * dy * chain[j];
        }
        for (const ExperimentLayout::Direct& d : L.direct)
          S_row[d.column] += dr_dx * (d.own ? w.hq[d.index] : w.hp[d.index]) * chain[d.column];
      }
      // ∂(e/σ)/∂σ = −(e/σ)/σ; ∂√(2|e|/b)/∂b = −r/(2b).
      if (sigma >= 0) S_row[sigma] += -(laplace ? 0.5 : 1.0) * rr / alpha[sigma] * chain[sigma];
    }
  }
  for (const SigmaRow& s : sigma_rows_) {
    const double sigma = alpha[s.column];
    const double rho = std::sqrt(2.0 * s.samples * (std::log(sigma / s.lower) + 1.0));
    r[s.row] = rho;
    J += 0.5 * rho * rho;
    if (S != nullptr) S[static_cast<std::size_t>(s.row) * q + s.column] = s.samples / (sigma * rho) * chain[s.column];
  }
  return std::isfinite(J) ? J : std::numeric_limits<double>::infinity();
}

std::vector<double> simulate_states(const ModelPtr& model, const CvodesOptions& fit_integrator,
                                    const Experiment& experiment, const std::vector<double>& parameters,
                                    const std::vector<double>& times) {
  const int n = model->num_states();
  const std::string of_model = "model '" + model->name() + "'";
  require_size("problem.x0", experiment.x0, n, of_model + " states");
  require_finite("problem.x0", experiment.x0);
  require_size("parameters", parameters, model->num_parameters(), of_model + " parameters");
  if (experiment.input.num_controls() != model->num_controls())
    throw InputError("input", "gives " + std::to_string(experiment.input.num_controls()) + " controls; " + of_model +
                                  " has " + std::to_string(model->num_controls()));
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
  synthesis.atol = std::min(fit_integrator.atol, 1e-10) * 1e-6;
  synthesis.max_steps = std::max(fit_integrator.max_steps, 1000000L);
  CvodesSensitivityIntegrator integrator(model.dynamics(), {}, synthesis);
  std::vector<double> x(times.size() * n);
  const IntegrationStatus st =
      integrator.integrate(parameters.data(), experiment.x0.data(), experiment.input, times, x.data(), nullptr);
  if (!st.ok) throw InputError("synthesising the data failed: " + st.message);
  return x;
}

std::vector<double> observe(const ObservationFunction* observation, const std::vector<double>& times,
                            const std::vector<double>& states, int n, const std::vector<double>& parameters,
                            const std::vector<double>& observation_parameters) {
  if (observation == nullptr) return states;
  const int ny = observation->num_outputs();
  require_size("observable_parameters", observation_parameters, observation->num_parameters(),
               "the observables' parameters");
  std::vector<double> y(times.size() * ny);
  for (std::size_t k = 0; k < times.size(); ++k)
    for (int o = 0; o < ny; ++o)
      y[k * ny + o] = observation->evaluate(o, times[k], states.data() + k * n, parameters.data(),
                                            observation_parameters.data(), nullptr, nullptr, nullptr);
  return y;
}

std::vector<double> synthesize_observations(const ModelPtr& model, const ObservationFunction* observation,
                                            const CvodesOptions& fit_integrator, const Experiment& experiment,
                                            const std::vector<double>& parameters,
                                            const std::vector<double>& observation_parameters,
                                            const std::vector<double>& times, const std::vector<double>& sigma,
                                            std::uint64_t seed) {
  const int n = model->num_states();
  std::vector<double> y =
      observe(observation, times, simulate_states(model, fit_integrator, experiment, parameters, times), n, parameters,
              observation_parameters);
  const int ny = observation != nullptr ? observation->num_outputs() : n;
  if (!sigma.empty()) {
    require_size("data.noise", sigma, ny,
                 observation != nullptr ? "the observables" : "model '" + model->name() + "' states");
    // The noise is added on each observable's transformed scale, T⁻¹(T(y) + σε):
    // multiplicative for one observed on a log scale, as the fit will read it.
    const std::vector<Transformation>& on = experiment.data.noise.transformation;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (std::size_t k = 0; k < times.size(); ++k)
      for (int i = 0; i < ny; ++i) {
        double& v = y[k * ny + i];
        const Transformation tr = static_cast<std::size_t>(i) < on.size() ? on[i] : Transformation::kLinear;
        const double z = sigma[i] * normal(rng);
        if (tr == Transformation::kLinear) {
          v += z;
          continue;
        }
        if (!(v > 0.0))
          throw InputError("synthesising the data: " + std::string(observation != nullptr ? "observable " : "state ") +
                           std::to_string(i) + " is " + format_number(v) + " at t = " + format_number(times[k]) +
                           ", which has no " + to_string(tr) + " (noise.transformation)");
        v = tr == Transformation::kLog ? v * std::exp(z) : v * std::pow(10.0, z);
      }
  }
  return y;
}

}  // namespace attain
