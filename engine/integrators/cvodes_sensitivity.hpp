// CVODES (SUNDIALS 6) with forward sensitivities: x(t_k) and ∂x(t_k)/∂p_j for a
// chosen subset of parameters, from one adaptive BDF (or Adams) integration. The
// sensitivity right-hand side f_x·s_j + ∂f/∂p_j and the Newton Jacobian f_x come
// from the model's AD Jacobians. One integrator per thread: it owns its CVODES
// memory; the model is shared read-only. No exception crosses a CVODES callback:
// a non-finite derivative is a recoverable error (CVODES retries with a smaller
// step), anything else a fatal one, reported in the returned status.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/integrators/input_signal.hpp"
#include "engine/model/model.hpp"

namespace attain {

struct CvodesOptions {
  double rtol = 1e-8;
  double atol = 1e-10;
  bool bdf = true;  // false: Adams–Moulton
  // Newton iterations with the AD Jacobian (stiff problems), or fixed-point
  // (functional) iterations: no Jacobian, no linear solve, for non-stiff problems.
  bool newton = true;
  long max_steps = 100000;
  // The identification's integrator: CVODES (BDF or Adams, above), or the explicit
  // Dormand–Prince 5(4) pair (engine/integrators/dopri5_sensitivity.hpp), which
  // uses rtol, atol and max_steps only.
  bool dopri5 = false;

  void validate() const;  // InputError naming "cvodes.rtol", ...
};

// Which integrator an identification runs; results files store the code with the names
// by code in /enumerations/integrator.
enum class IntegratorMethod { kDopri5 = 0, kCvodesBdf = 1, kCvodesAdams = 2 };
inline constexpr std::array<IntegratorMethod, 3> kIntegratorMethods = {
    IntegratorMethod::kDopri5, IntegratorMethod::kCvodesBdf, IntegratorMethod::kCvodesAdams};
// "dopri5", "cvodes_bdf", "cvodes_adams": the names specs and results files use.
const char* to_string(IntegratorMethod m);
std::optional<IntegratorMethod> parse_integrator_method(std::string_view name);
IntegratorMethod integrator_method(const CvodesOptions& o);
// Sets the choice of integrator (dopri5, bdf); the iteration and tolerances are left alone.
void set_integrator_method(CvodesOptions& o, IntegratorMethod m);

// The integrator as results files name it: to_string(integrator_method(o)).
std::string integrator_name(const CvodesOptions& o);

struct IntegrationStatus {
  bool ok = true;
  std::string message;  // why it failed
  long steps = 0;
};

// x(t_k) and, for chosen parameters, ∂x(t_k)/∂p_j. One per thread (it owns its
// working memory); the model is shared read-only.
class SensitivityIntegrator {
 public:
  SensitivityIntegrator() = default;
  virtual ~SensitivityIntegrator() = default;
  SensitivityIntegrator(const SensitivityIntegrator&) = delete;
  SensitivityIntegrator& operator=(const SensitivityIntegrator&) = delete;

  // From x0 at t = 0 under `input`, writes x(t_k) to x (K × n, row-major) and,
  // when sens is not null, ∂x_i(t_k)/∂p_j to sens[(k·n + i)·q + j]. times must be
  // non-negative and increasing.
  virtual IntegrationStatus integrate(const double* p, const double* x0, const InputSignal& input,
                                      const std::vector<double>& times, double* x, double* sens) = 0;
};

// A sensitivity's direction, as the integrators' `sens_params` list them: an entry j ≥ 0 is the
// model's parameter p_j (ṡ = f_x s + ∂f/∂p_j, s(0) = 0); an entry initial_state_direction(i)
// is the initial state x0_i (ṡ = f_x s, s(0) = e_i), which an identification estimates
// like a parameter.
constexpr int initial_state_direction(int state) { return -1 - state; }
constexpr bool is_initial_state_direction(int direction) { return direction < 0; }
constexpr int initial_state_of(int direction) { return -1 - direction; }

// sens_params: directions as above. CVODES or Dormand–Prince by options.dopri5.
std::unique_ptr<SensitivityIntegrator> make_sensitivity_integrator(DynamicsPtr model, std::vector<int> sens_params,
                                                                   const CvodesOptions& options);

class CvodesSensitivityIntegrator final : public SensitivityIntegrator {
 public:
  CvodesSensitivityIntegrator(DynamicsPtr model, std::vector<int> sens_params, CvodesOptions options);
  ~CvodesSensitivityIntegrator() override;

  IntegrationStatus integrate(const double* p, const double* x0, const InputSignal& input,
                              const std::vector<double>& times, double* x, double* sens) override;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace attain
