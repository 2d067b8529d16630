// The RK4 integrator compiled for one AD model: the kernels of rk4_kernel.hpp
// instantiated on AutoDiffModel<M>'s right-hand side and Jacobian, inlined, with
// n and m known at compile time (no virtual call per stage, the small loops
// unrolled). Same arithmetic as the generic integrator, in the same order.
#pragma once

#include "engine/integrators/rk4.hpp"
#include "engine/integrators/rk4_kernel.hpp"
#include "engine/model/autodiff_model.hpp"

namespace attain {

template <class M>
class CompiledRk4 final : public Rk4Integrator {
 public:
  using Dynamics = AutoDiffModel<M>;
  static constexpr int n = Dynamics::n;
  static constexpr int m = Dynamics::m;
  // An autonomous model's f_t = 0 is neither stored per stage nor read back.
  static constexpr bool kTime = !Dynamics::autonomous;
  static constexpr int kMaxRowsSideBySide = 16;

  Rk4Result simulate(const double* p, const double* x0, const TimeGrid& grid, const double* u, Rk4Workspace& ws,
                     bool with_jacobians) const override {
    auto eval = [p](double t, const double* X, const double* uj, double* f) {
      M::template rhs<double, double>(t, X, uj, p, f);
    };
    auto eval_jac = [p](double t, const double* X, const double* uj, double* f, double* J) {
      Dynamics::jacobian_xu(t, X, uj, p, f, J, J + n * n, kTime ? J + n * (n + m) : nullptr);
    };
    return rk4_forward_kernel<n, kTime>(n, m, eval, eval_jac, x0, grid, u, ws, with_jacobians);
  }

 private:
  void reverse_sweep(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                     double* grad_tau, double* grad_x0) const override {
    rk4_adjoint_kernel<n, m, kTime>(n, m, grid, lambda_final, ws, grad_u, grad_tau, grad_x0);
  }
  void reverse_sweep_rows(const TimeGrid& grid, const double* seeds, int rows, Rk4Workspace& ws,
                          double* grad_u) const override {
    // The residual Jacobian's n rows side by side; its 7·n² doubles live on the
    // stack, so a large model runs them one after the other instead.
    if constexpr (n <= kMaxRowsSideBySide) {
      if (rows == n) {
        rk4_adjoint_rows_kernel<n, m, kTime, n>(grid, seeds, ws, grad_u);
        return;
      }
    }
    const std::size_t V = static_cast<std::size_t>(grid.intervals) * m;
    for (int r = 0; r < rows; ++r)
      rk4_adjoint_kernel<n, m, kTime>(n, m, grid, seeds + static_cast<std::size_t>(r) * n, ws, grad_u + r * V, nullptr,
                                      nullptr);
  }
};

}  // namespace attain
