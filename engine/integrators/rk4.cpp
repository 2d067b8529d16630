#include "engine/errors.hpp"
#include "engine/integrators/rk4.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/integrators/rk4_kernel.hpp"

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

void Rk4Integrator::adjoint(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                            double* grad_tau, double* grad_x0) const {
  ATTAIN_ASSERT(ws.has_jacobians, "rk4 adjoint: the forward sweep did not store its Jacobians");
  reverse_sweep(grid, lambda_final, ws, grad_u, grad_tau, grad_x0);
}

void Rk4Integrator::adjoint_rows(const TimeGrid& grid, const double* seeds, int rows, Rk4Workspace& ws,
                                 double* grad_u) const {
  ATTAIN_ASSERT(ws.has_jacobians, "rk4 adjoint: the forward sweep did not store its Jacobians");
  reverse_sweep_rows(grid, seeds, rows, ws, grad_u);
}

namespace {

// The kernels over a Model's virtual calls, sizes at run time.
Rk4Result generic_simulate(const Model& model, const double* p, const double* x0, const TimeGrid& grid, const double* u,
                           Rk4Workspace& ws, bool with_jacobians) {
  const int n = model.num_states();
  const int m = model.num_controls();
  auto eval = [&](double t, const double* X, const double* uj, double* f) { model.rhs(t, X, uj, p, f); };
  auto eval_jac = [&](double t, const double* X, const double* uj, double* f, double* J) {
    model.rhs_jacobian(t, X, uj, p, f, J, J + n * n, J + n * (n + m));
  };
  return rk4_forward_kernel<0>(n, m, eval, eval_jac, x0, grid, u, ws, with_jacobians);
}

void generic_reverse_sweep(const Model& model, const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws,
                           double* grad_u, double* grad_tau, double* grad_x0) {
  rk4_adjoint_kernel<0, 0>(model.num_states(), model.num_controls(), grid, lambda_final, ws, grad_u, grad_tau, grad_x0);
}

class GenericRk4 final : public Rk4Integrator {
 public:
  explicit GenericRk4(DynamicsPtr model) : model_(std::move(model)) {}

  Rk4Result simulate(const double* p, const double* x0, const TimeGrid& grid, const double* u, Rk4Workspace& ws,
                     bool with_jacobians) const override {
    return generic_simulate(*model_, p, x0, grid, u, ws, with_jacobians);
  }

 private:
  void reverse_sweep(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                     double* grad_tau, double* grad_x0) const override {
    generic_reverse_sweep(*model_, grid, lambda_final, ws, grad_u, grad_tau, grad_x0);
  }
  void reverse_sweep_rows(const TimeGrid& grid, const double* seeds, int rows, Rk4Workspace& ws,
                          double* grad_u) const override {
    const int n = model_->num_states();
    const std::size_t V = static_cast<std::size_t>(grid.intervals) * model_->num_controls();
    for (int r = 0; r < rows; ++r)
      generic_reverse_sweep(*model_, grid, seeds + static_cast<std::size_t>(r) * n, ws, grad_u + r * V, nullptr,
                            nullptr);
  }

  DynamicsPtr model_;
};

}  // namespace

Rk4IntegratorPtr make_generic_rk4(DynamicsPtr model) {
  ATTAIN_ASSERT(model != nullptr, "make_generic_rk4: no model");
  return std::make_shared<const GenericRk4>(std::move(model));
}

Rk4Result rk4_simulate(const Model& model, const double* p, const double* x0, const TimeGrid& grid, const double* u,
                       Rk4Workspace& ws, bool with_jacobians) {
  return generic_simulate(model, p, x0, grid, u, ws, with_jacobians);
}

void rk4_adjoint(const Model& model, const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                 double* grad_tau, double* grad_x0) {
  ATTAIN_ASSERT(ws.has_jacobians, "rk4 adjoint: the forward sweep did not store its Jacobians");
  generic_reverse_sweep(model, grid, lambda_final, ws, grad_u, grad_tau, grad_x0);
}

}  // namespace attain
