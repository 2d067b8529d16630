// The identification problem of the thesis's chapter IV: find α, a subset of a
// model's parameters within bounds, minimising
//   J(α) = ½ Σ_k w_k ‖W (h(t_k, x(t_k; α), α) − y_k)‖²
// over observations y_k at times t_k of x from x0 under a known input u(t) — of the
// states (h = x, the thesis's case) or of observables y = h(t, x, p, q) — summed over
// the experiments of a study (each its own x0, input and data). With
// w_k = 1 this is the sum form; with the trapezoidal weights of the samples it
// approximates the thesis's integral form (eq. 4.2). The optimisers work on θ:
// θ = α for a linear-scale parameter, θ = ln α for a log-scale one.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/compiled_model.hpp"
#include "engine/integrators/cvodes_sensitivity.hpp"
#include "engine/model/model.hpp"
#include "engine/problems/observation.hpp"

namespace attain {

enum class ParameterScale { kLinear, kLog };

// How the residuals are read. Least squares (the thesis's): J is the weighted sum
// of squares above, a number without a statistical meaning of its own. Gaussian:
// y_k,i = x_i(t_k) + ε with ε ~ N(0, σ_i²) independent, so that
//   −ln L(α) = ½ Σ_k Σ_i ((x_i(t_k) − y_k,i)/σ_i)² + Σ_i K ln(√(2π) σ_i) = J(α) + c,
// J the least-squares cost with W = diag(1/σ) (a state of weight 0 is not
// observed and adds nothing); likelihood ratios, profiles and confidence
// intervals are then in the units statisticians expect. A σ_i estimated with the
// parameters (EstimatedQuantity::kNoiseSigma) makes the K ln σ_i terms depend on them:
// −ln L is then J + c with J the sum of squares of the scaled residuals and one more
// residual per estimated σ (IdentificationProblem::SigmaRow).
//
// Laplace: ε has density exp(−|ε|/b_i)/(2 b_i), so that
//   −ln L(α) = Σ_k Σ_i |x_i(t_k) − y_k,i|/b_i + Σ_i K ln(2 b_i),
// the residuals' sum of absolute values, robust to outliers. It is written as the sum of
// squares of r = √(2|e|/b), whose Gauss–Newton model is iteratively reweighted least
// squares for the absolute values (weights 1/|e|): LM minimises it unchanged, and
// ∇J = Sᵀr is the exact gradient Σ sign(e)/b ∂x/∂θ wherever no residual is zero.
enum class NoiseKind { kLeastSquares, kGaussian, kLaplace };
// "least_squares", "gaussian", "laplace": as specs and results files name them.
const char* to_string(NoiseKind kind);
// Whether the cost is a negative log-likelihood (up to the offset c).
constexpr bool is_likelihood(NoiseKind kind) { return kind != NoiseKind::kLeastSquares; }

// How an observable (a state, or an observation function's output) is compared with its data: on its own scale, or on
// its logarithm's (natural or decimal): r = T(x) − T(y), so that noise that is multiplicative on x is additive on T(x),
// as for concentrations and counts. The data must then be positive.
enum class Transformation { kLinear, kLog, kLog10 };
// "lin", "log", "log10": as specs (and PEtab) name them.
const char* to_string(Transformation t);

struct NoiseModel {
  NoiseKind kind = NoiseKind::kLeastSquares;
  // Per observable (empty: every one linear); σ and the residuals are on the transformed scale.
  std::vector<Transformation> transformation;
  // Per observable, > 0: the noise's scale, the standard deviation σ (Gaussian) or the Laplace
  // scale b (its mean absolute deviation).
  std::vector<double> sigma;
};

// The observables are the states (y = x, n of them) unless the study has an observation
// function h (IdentificationProblemData::observation), whose outputs they are (ny).
struct Observations {
  std::vector<double> t;        // K increasing, ≥ 0
  std::vector<double> y;        // K × ny, row-major; NaN: not observed at that time (missing)
  std::vector<double> weights;  // W's diagonal (ny); empty: ones. Gaussian: 1 observed, 0 not
  bool integral = false;        // trapezoidal weights (eq. 4.2) instead of the plain sum
  NoiseModel noise;
};

// One experiment of a study: the system started from its x0, driven by its input,
// observed at its times. The experiments of a study share the model and the estimated
// parameters; each may hold parameters of its own at other values (its conditions).
struct Experiment {
  std::string name;  // how the spec and the reports name it; "" in a one-experiment study
  std::vector<double> x0;
  InputSignal input;
  Observations data;
  std::vector<double> parameters;              // the model's full vector in this experiment; empty: the study's
  std::vector<double> observation_parameters;  // h's q in this experiment; empty: the study's
};

// What an estimated parameter is: one of the model's parameters, a component of the
// initial state (its sensitivities start from e_i), the noise's standard deviation σ
// of one observable (with its ln σ terms in −ln L), or one of the observation
// function's own parameters (a scale, an offset: it acts on h alone, not on x).
enum class EstimatedQuantity { kParameter, kInitialState, kNoiseSigma, kObservationParameter };

// A place an estimated parameter acts: a quantity of one experiment, or of every one.
struct EstimatedTarget {
  EstimatedQuantity quantity = EstimatedQuantity::kParameter;
  int index = -1;
  int experiment = -1;
};

struct EstimatedParameter {
  std::string name;
  // The model's parameter (kParameter), state (kInitialState), observable (kNoiseSigma) or
  // the observation function's parameter (kObservationParameter).
  int index = -1;
  double lower = 0.0, upper = 0.0;
  ParameterScale scale = ParameterScale::kLinear;
  EstimatedQuantity quantity = EstimatedQuantity::kParameter;
  int experiment = -1;  // the one experiment it belongs to, or -1: shared by every experiment
  // More places the same unknown acts (one value, several places): one noise level for two
  // observables, one initial state for two experiments, a parameter of some experiments
  // only (PEtab's condition-specific parameters). Empty: it acts where the fields above say.
  std::vector<EstimatedTarget> also;

  // Where it acts: {quantity, index, experiment}, then `also`.
  [[nodiscard]] std::vector<EstimatedTarget> targets() const {
    std::vector<EstimatedTarget> all{{quantity, index, experiment}};
    all.insert(all.end(), also.begin(), also.end());
    return all;
  }
  [[nodiscard]] bool is_noise_level() const {
    for (const EstimatedTarget& t : targets())
      if (t.quantity == EstimatedQuantity::kNoiseSigma) return true;
    return false;
  }
};

struct IdentificationProblemData {
  ModelPtr model;
  std::vector<double> parameters;              // all of them: the fixed values and the starting defaults
  ObservationPtr observation;                  // null: the data observe the states
  std::vector<double> observation_parameters;  // h's q: the fixed values and the starting defaults
  std::vector<Experiment> experiments;
  std::vector<EstimatedParameter> estimated;
  CvodesOptions cvodes;

  // The study's noise model: every experiment's (the problem refuses a mixture).
  [[nodiscard]] NoiseKind noise_kind() const {
    return experiments.empty() ? NoiseKind::kLeastSquares : experiments.front().data.noise.kind;
  }
  // The observables (the data's columns): h's outputs, or the model's states.
  [[nodiscard]] const std::vector<NamedQuantity>& observables() const {
    return observation ? observation->outputs() : model->info().states;
  }
  [[nodiscard]] int num_observables() const { return static_cast<int>(observables().size()); }
};

// The model's solution x(t_k) under `parameters` (all of the model's), from the
// experiment's x0 under its input, integrated by CVODES BDF at rtol kSynthesisRtol
// whatever the fit's integrator. Row-major K × n.
inline constexpr double kSynthesisRtol = 1e-14;
std::vector<double> simulate_states(const ModelPtr& model, const CvodesOptions& fit_integrator,
                                    const Experiment& experiment, const std::vector<double>& parameters,
                                    const std::vector<double>& times);

// The observables at the times of `states` (K × n): h(t_k, x_k, p, q), K × ny; the
// states themselves when observation is null.
std::vector<double> observe(const ObservationFunction* observation, const std::vector<double>& times,
                            const std::vector<double>& states, int n, const std::vector<double>& parameters,
                            const std::vector<double>& observation_parameters);

// Synthetic data of one experiment: the observables of simulate_states (h's outputs under
// observation_parameters, or the states), plus Gaussian noise of standard deviation
// sigma[o] per observable from a generator seeded by `seed` alone (so the data can be
// regenerated), added on the scale the experiment's noise.transformation compares each
// observable on. Row-major K × ny.
std::vector<double> synthesize_observations(const ModelPtr& model, const ObservationFunction* observation,
                                            const CvodesOptions& fit_integrator, const Experiment& experiment,
                                            const std::vector<double>& parameters,
                                            const std::vector<double>& observation_parameters,
                                            const std::vector<double>& times, const std::vector<double>& sigma,
                                            std::uint64_t seed);

// One thread's working memory for an identification problem: an integrator per
// experiment (each with the sensitivity directions of its own parameters) and buffers.
struct IdentificationWorkspace {
  std::vector<std::unique_ptr<SensitivityIntegrator>> integrators;
  std::vector<double> x, sens, p, x0, q;
  std::vector<double> hx, hp, hq;  // an observable's gradients
};

class IdentificationProblem {
 public:
  explicit IdentificationProblem(IdentificationProblemData data);  // InputError naming the field

  [[nodiscard]] const IdentificationProblemData& data() const { return data_; }
  [[nodiscard]] int num_parameters() const { return static_cast<int>(data_.estimated.size()); }
  [[nodiscard]] int num_experiments() const { return static_cast<int>(data_.experiments.size()); }
  // Every experiment's data residuals in turn (one per observed value: an observable of
  // weight ≠ 0 at a time its data hold a number, not NaN), then one per estimated σ.
  [[nodiscard]] int num_residuals() const { return num_residuals_; }
  [[nodiscard]] int num_states() const { return data_.model->num_states(); }
  [[nodiscard]] int num_observables() const { return data_.num_observables(); }
  // Experiment e's rows of r: [first, first + count).
  [[nodiscard]] int first_residual(int e) const { return layout_[e].first_row; }
  [[nodiscard]] int residual_count(int e) const { return layout_[e].rows; }
  // Whether estimated parameter j acts on experiment e.
  [[nodiscard]] bool acts_on(int j, int e) const;
  [[nodiscard]] std::vector<double> theta_lower() const;
  [[nodiscard]] std::vector<double> theta_upper() const;
  [[nodiscard]] std::vector<double> alpha_from_theta(const std::vector<double>& theta) const;
  [[nodiscard]] std::vector<double> theta_from_alpha(const std::vector<double>& alpha) const;
  // The model's full parameter vector of experiment e (default 0) with α put in.
  [[nodiscard]] std::vector<double> full_parameters(const std::vector<double>& alpha, int e = 0) const;
  // Experiment e's initial state with α put in.
  [[nodiscard]] std::vector<double> initial_state(const std::vector<double>& alpha, int e = 0) const;
  // The observation function's q in experiment e with α put in (empty without one).
  [[nodiscard]] std::vector<double> observation_parameters(const std::vector<double>& alpha, int e = 0) const;

  // r and, when S is not null, S = ∂r/∂θ (num_residuals × q, row-major). Returns J;
  // +inf when an integration fails (the reason in *why).
  double residuals(const double* theta, double* r, double* S, IdentificationWorkspace& workspace,
                   std::string* why = nullptr) const;

  // c in −ln L = J + c (Gaussian noise); 0 for least squares, whose J is reported as is.
  [[nodiscard]] double cost_offset() const { return cost_offset_; }

  // The working memory of one thread.
  [[nodiscard]] std::unique_ptr<IdentificationWorkspace> make_workspace() const;

 private:
  struct ExperimentLayout {
    int first_row = 0, rows = 0;
    std::vector<int> columns;     // the estimated parameters that act on it through x (θ's columns)
    std::vector<int> directions;  // their sensitivity directions, in the same order
    // With an observation function, the estimated parameters h depends on directly: the
    // model's (through ∂h/∂p) and h's own (∂h/∂q), with their index in p or q.
    struct Direct {
      int column = 0, index = 0;
      bool own = false;  // h's q, not the model's p
    };
    std::vector<Direct> direct;
    std::vector<double> sqrt_w;   // per sample: √(trapezoid weight) or 1
    std::vector<double> state_w;  // per observable: W's diagonal, or 1/σ where observed and σ known
    std::vector<int> sigma_of;    // per observable: the estimated σ's column, or -1
    struct Entry {
      int k = 0, i = 0;  // the sample and the observable
      double ty = 0.0;   // T(y): the datum on its transformed scale
    };
    std::vector<Entry> entries;                  // a residual each, in sample order
    std::vector<Transformation> transformation;  // per observable
  };
  // An estimated σ's extra residual ρ = √(2 K ln(σ/σ_lo) + 2K) adds ½ρ² = K ln σ + const,
  // the likelihood's K ln σ over the K samples it scales, to a sum of squares.
  struct SigmaRow {
    int column = 0, row = 0;
    double samples = 0.0, lower = 0.0;
  };
  // values (experiment e's) with the estimates of `quantity` that act on e put in from α.
  [[nodiscard]] std::vector<double> with_estimates(std::vector<double> values, EstimatedQuantity quantity,
                                                   const std::vector<double>& alpha, int e) const;

  IdentificationProblemData data_;
  std::vector<ExperimentLayout> layout_;
  std::vector<SigmaRow> sigma_rows_;
  int num_residuals_ = 0;
  double cost_offset_ = 0.0;
};

}  // namespace attain
