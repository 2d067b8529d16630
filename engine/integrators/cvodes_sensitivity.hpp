// CVODES (SUNDIALS 6) with forward sensitivities: x(t_k) and ∂x(t_k)/∂p_j for a
// chosen subset of parameters, from one adaptive BDF (or Adams) integration. The
// sensitivity right-hand side f_x·s_j + ∂f/∂p_j and the Newton Jacobian f_x come
// from the model's AD Jacobians. One integrator per thread: it owns its CVODES
// memory; the model is shared read-only. No exception crosses a CVODES callback:
// a non-finite derivative is a recoverable error (CVODES retries with a smaller
// step), anything else a fatal one, reported in the returned status.
#pragma once

#include <memory>
#include <string>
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

  void validate() const;  // InputError naming "cvodes.rtol", ...
};

struct IntegrationStatus {
  bool ok = true;
  std::string message;  // why it failed
  long steps = 0;
};

class SensitivityIntegrator {
 public:
  // sens_params: indices into the model's parameter vector.
  SensitivityIntegrator(DynamicsPtr model, std::vector<int> sens_params, CvodesOptions options);
  ~SensitivityIntegrator();
  SensitivityIntegrator(const SensitivityIntegrator&) = delete;
  SensitivityIntegrator& operator=(const SensitivityIntegrator&) = delete;

  // From x0 at t = 0 under `input`, writes x(t_k) to x (K × n, row-major) and,
  // when sens is not null, ∂x_i(t_k)/∂p_j to sens[(k·n + i)·q + j]. times must be
  // non-negative and increasing.
  IntegrationStatus integrate(const double* p, const double* x0, const InputSignal& input,
                              const std::vector<double>& times, double* x, double* sens);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace attain
