// The identification problem of the thesis's chapter IV: find α, a subset of a
// model's parameters within bounds, minimising
//   J(α) = ½ Σ_k w_k ‖W (x(t_k; α) − y_k)‖²
// over observations y_k at times t_k of x from x0 under a known input u(t). With
// w_k = 1 this is the sum form; with the trapezoidal weights of the samples it
// approximates the thesis's integral form (eq. 4.2). The optimisers work on θ:
// θ = α for a linear-scale parameter, θ = ln α for a log-scale one.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/compiled_model.hpp"
#include "engine/integrators/cvodes_sensitivity.hpp"
#include "engine/model/model.hpp"

namespace attain {

enum class ParameterScale { kLinear, kLog };

struct EstimatedParameter {
  std::string name;
  int index = -1;  // in the model's parameter vector
  double lower = 0.0, upper = 0.0;
  ParameterScale scale = ParameterScale::kLinear;
};

// How the residuals are read. Least squares (the thesis's): J is the weighted sum
// of squares above, a number without a statistical meaning of its own. Gaussian:
// y_k,i = x_i(t_k) + ε with ε ~ N(0, σ_i²) independent, so that
//   −ln L(α) = ½ Σ_k Σ_i ((x_i(t_k) − y_k,i)/σ_i)² + Σ_i K ln(√(2π) σ_i) = J(α) + c,
// J the least-squares cost with W = diag(1/σ) (a state of weight 0 is not
// observed and adds nothing); likelihood ratios, profiles and confidence
// intervals are then in the units statisticians expect.
enum class NoiseKind { kLeastSquares, kGaussian };

struct NoiseModel {
  NoiseKind kind = NoiseKind::kLeastSquares;
  std::vector<double> sigma;  // per state (Gaussian), > 0
};

struct Observations {
  std::vector<double> t;        // K increasing, ≥ 0
  std::vector<double> y;        // K × n, row-major
  std::vector<double> weights;  // W's diagonal (n); empty: ones. Gaussian: 1 observed, 0 not
  bool integral = false;        // trapezoidal weights (eq. 4.2) instead of the plain sum
  NoiseModel noise;
};

struct IdentificationProblemData {
  ModelPtr model;
  std::vector<double> parameters;  // all of them: the fixed values and the starting defaults
  std::vector<double> x0;
  InputSignal input;
  Observations data;
  std::vector<EstimatedParameter> estimated;
  CvodesOptions cvodes;
};

// Synthetic data: x(t_k) under `parameters` (all of the model's), integrated by
// CVODES BDF at rtol kSynthesisRtol whatever the fit's integrator, plus Gaussian
// noise of standard deviation sigma[i] per state from a generator seeded by `seed`
// alone (so the data can be regenerated). Row-major K × n.
inline constexpr double kSynthesisRtol = 1e-14;
std::vector<double> synthesize_observations(const IdentificationProblemData& setup,
                                            const std::vector<double>& parameters, const std::vector<double>& times,
                                            const std::vector<double>& sigma, std::uint64_t seed);

class IdentificationProblem {
 public:
  explicit IdentificationProblem(IdentificationProblemData data);  // InputError naming the field

  [[nodiscard]] const IdentificationProblemData& data() const { return data_; }
  [[nodiscard]] int num_parameters() const { return static_cast<int>(data_.estimated.size()); }
  [[nodiscard]] int num_residuals() const { return static_cast<int>(data_.data.t.size()) * num_states(); }
  [[nodiscard]] int num_states() const { return data_.model->num_states(); }
  [[nodiscard]] std::vector<double> theta_lower() const;
  [[nodiscard]] std::vector<double> theta_upper() const;
  [[nodiscard]] std::vector<double> alpha_from_theta(const std::vector<double>& theta) const;
  [[nodiscard]] std::vector<double> theta_from_alpha(const std::vector<double>& alpha) const;
  // The model's full parameter vector with α put in.
  [[nodiscard]] std::vector<double> full_parameters(const std::vector<double>& alpha) const;

  // r (K·n) and, when S is not null, S = ∂r/∂θ (K·n × q, row-major). Returns J;
  // +inf when the integration fails (the reason in *why).
  double residuals(const double* theta, double* r, double* S, SensitivityIntegrator& integrator,
                   std::string* why = nullptr) const;

  // c in −ln L = J + c (Gaussian noise); 0 for least squares, whose J is reported as is.
  [[nodiscard]] double cost_offset() const { return cost_offset_; }

  // An integrator for this problem's sensitivities (one per thread).
  [[nodiscard]] std::unique_ptr<SensitivityIntegrator> make_integrator() const;

 private:
  IdentificationProblemData data_;
  std::vector<double> sqrt_w_;   // per sample: √(trapezoid weight) or 1
  std::vector<double> state_w_;  // per state: W's diagonal, or 1/σ where observed (Gaussian)
  double cost_offset_ = 0.0;
  std::vector<int> indices_;
};

}  // namespace attain
