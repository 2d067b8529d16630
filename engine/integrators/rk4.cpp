#include "engine/integrators/rk4.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace attain {

void Rk4Workspace::resize(int n, int m, int steps, bool with_jacobians) {
  if (with_jacobians) jacobians.resize(static_cast<std::size_t>(steps) * 4 * n * (n + m + 1));
  has_jacobians = with_jacobians;
  nodes.resize(static_cast<std::size_t>(steps + 1) * n);
  slopes.resize(static_cast<std::size_t>(steps) * 4 * n);
  costate.resize(static_cast<std::size_t>(steps + 1) * n);
  stage.resize(n);
  fx.resize(static_cast<std::size_t>(n) * n);
  fu.resize(static_cast<std::size_t>(n) * std::max(m, 1));
  ft.resize(n);
  lam.resize(n);
  xbar.resize(n);
  kbar.resize(4 * static_cast<std::size_t>(n));
  tmp.resize(n);
  stage_bar.resize(n);
}

Rk4Result rk4_simulate(const Model& model, const double* p, const double* x0,
                       const TimeGrid& grid, const double* u, Rk4Workspace& ws,
                       bool with_jacobians) {
  return model.simulate_rk4(p, x0, grid, u, ws, with_jacobians);
}

void rk4_adjoint(const Model& model, const TimeGrid& grid, const double* lambda_final,
                 Rk4Workspace& ws, double* grad_u, double* grad_tau, double* grad_x0) {
  if (!ws.has_jacobians)
    throw std::logic_error("rk4_adjoint: the forward sweep did not store its Jacobians");
  model.adjoint_rk4(grid, lambda_final, ws, grad_u, grad_tau, grad_x0);
}

}  // namespace attain
