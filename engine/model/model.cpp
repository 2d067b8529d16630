#include "engine/model/model.hpp"

#include "engine/integrators/rk4_kernel.hpp"

namespace attain {

Rk4Result Model::simulate_rk4(const double* p, const double* x0, const TimeGrid& grid,
                              const double* u, Rk4Workspace& ws, bool with_jacobians) const {
  const int n = num_states();
  const int m = num_controls();
  auto eval = [&](double t, const double* X, const double* uj, double* f) { rhs(t, X, uj, p, f); };
  auto eval_jac = [&](double t, const double* X, const double* uj, double* f, double* J) {
    rhs_jacobian(t, X, uj, p, f, J, J + n * n, J + n * (n + m));
  };
  return rk4_forward_kernel<0>(n, m, eval, eval_jac, x0, grid, u, ws, with_jacobians);
}

void Model::adjoint_rk4(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws,
                        double* grad_u, double* grad_tau, double* grad_x0) const {
  rk4_adjoint_kernel<0, 0>(num_states(), num_controls(), grid, lambda_final, ws, grad_u, grad_tau,
                           grad_x0);
}

}  // namespace attain
