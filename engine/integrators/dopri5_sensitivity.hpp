// Dormand–Prince 5(4) with forward sensitivities, for identification's small
// non-stiff models: x(t_k) and ∂x(t_k)/∂p_j by one adaptive explicit integration
// of the state and its variational equations ṡ_j = f_x s_j + ∂f/∂p_j together, the
// outputs from the method's 4th-order dense output (Hairer, Nørsett & Wanner,
// Solving ODEs I, II.6), restarted at the input's jumps.
//
// The steps are chosen by the states' error alone, as CVODES does here with
// CVodeSetSensErrCon off. So x(t_k) is the same whether or not sensitivities are
// asked for: an optimiser's cost-only trial and its cost-and-Jacobian evaluation
// see one function J(θ) (with the sensitivities in the error norm they differed by
// the tolerance, which near a noise-free optimum is most of J). An explicit RK
// step applied to the state and its variational equations is exactly the
// derivative of the step applied to the state (and the dense output is linear in
// the stages), so the sensitivities are the exact derivative of the computed x(t_k)
// with the step sizes held (internal numerical differentiation, Bock 1981): the
// gradient is the gradient of the J the optimiser minimises, to round-off,
// checked against finite differences in tests/engine/identification_problem_test.cpp.
// All storage is sized at construction: the step loop allocates nothing.
#pragma once

#include <vector>

#include "engine/integrators/cvodes_sensitivity.hpp"

namespace attain {

class Dopri5SensitivityIntegrator final : public SensitivityIntegrator {
 public:
  // options: rtol, atol and max_steps (the CVODES-only keys are ignored).
  Dopri5SensitivityIntegrator(DynamicsPtr model, std::vector<int> sens_params, CvodesOptions options);

  IntegrationStatus integrate(const double* p, const double* x0, const InputSignal& input,
                              const std::vector<double>& times, double* x, double* sens) override;

 private:
  // z' = F(t, z): the state and, with sensitivities, the variational equations.
  bool derivative(double t, const double* z, double* dz);
  double error_norm(const double* z_old, const double* z_new, const double* err) const;

  DynamicsPtr model_;
  std::vector<int> sens_;
  CvodesOptions options_;
  int n_ = 0, m_ = 0, np_ = 0, q_ = 0;
  int size_ = 0;  // of z: n, or n(1 + q) with sensitivities
  bool with_sens_ = false;

  const double* p_ = nullptr;
  const InputSignal* input_ = nullptr;
  bool piecewise_ = true;
  std::vector<double> u_, fx_, fp_, dx_, stops_;
  std::vector<double> z_, z_new_, err_, stage_;
  std::vector<std::vector<double>> k_;          // the seven stages
  std::vector<double> r1_, r2_, r3_, r4_, r5_;  // dense output
};

}  // namespace attain
