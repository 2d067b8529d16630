// Classical fixed-step RK4 over piecewise-constant controls, and its exact
// discrete adjoint.
//
// The interval [0, τ] is cut into N control intervals of equal length, each
// integrated with s RK4 steps of h = τ/(N s); the control of interval j is held
// over all stages of all its steps. `adjoint` is the reverse sweep of exactly
// those arithmetic operations (the derivative of the discrete map, not a
// discretisation of the continuous costate equation), so the gradient it returns
// is the exact gradient of the discretised cost: with respect to every control
// value, the initial state and the final time τ (through h).
//
// The integrator is built on the Model (the dynamics); the Model knows nothing of
// it. Two implementations of one interface, both instantiations of the kernels in
// rk4_kernel.hpp, so they compute the same arithmetic:
//   - generic (here, make_generic_rk4): any Model, one virtual rhs / rhs_jacobian
//     call per stage, sizes at run time;
//   - compiled (rk4_compiled.hpp, CompiledRk4<M>): an AutoDiffModel<M>'s
//     right-hand side inlined, n and m known at compile time.
// Which one a problem uses is decided where the model is made (see
// engine/compiled_model.hpp).
#pragma once

#include <memory>

#include "engine/integrators/rk4_types.hpp"
#include "engine/model/model.hpp"

namespace attain {

class Rk4Integrator {
 public:
  virtual ~Rk4Integrator() = default;

  // Integrates x' = f(t, x, u, p) from x0 under the controls u (interval-major:
  // u[j*m + c] is control c on interval j). Fills ws.nodes and ws.slopes, and with
  // `with_jacobians` the stage Jacobians that adjoint needs.
  virtual Rk4Result simulate(const double* p, const double* x0, const TimeGrid& grid, const double* u, Rk4Workspace& ws,
                             bool with_jacobians) const = 0;

  // Reverse sweep after simulate(..., with_jacobians = true) on the same grid. It
  // reads only the workspace (trajectory, slopes, stage Jacobians). lambda_final
  // is ∂J/∂x(τ). Writes ∂J/∂u (size N*m) to grad_u, and optionally ∂J/∂τ and
  // ∂J/∂x0 (size n). Fills ws.costate. Throws InternalError when the forward
  // sweep stored no Jacobians.
  void adjoint(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
               double* grad_tau = nullptr, double* grad_x0 = nullptr) const;

  // `rows` reverse sweeps at once: row r of seeds (rows × n) is ∂J_r/∂x(τ), row r
  // of grad_u (rows × N·m) gets ∂J_r/∂u. The same numbers as `rows` calls of
  // adjoint; the compiled integrator runs them side by side (for rows = n, the
  // residual Jacobian of a terminal problem). ws.costate is left undefined.
  void adjoint_rows(const TimeGrid& grid, const double* seeds, int rows, Rk4Workspace& ws, double* grad_u) const;

 private:
  virtual void reverse_sweep(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                             double* grad_tau, double* grad_x0) const = 0;
  virtual void reverse_sweep_rows(const TimeGrid& grid, const double* seeds, int rows, Rk4Workspace& ws,
                                  double* grad_u) const = 0;
};

using Rk4IntegratorPtr = std::shared_ptr<const Rk4Integrator>;

// The generic integrator over `model`'s virtual interface (it shares ownership).
Rk4IntegratorPtr make_generic_rk4(DynamicsPtr model);

// One-off integrations of a bare Model through the generic path (the CLI's
// `simulate`, tests). The problems go through their ModelPtr's integrator instead.
Rk4Result rk4_simulate(const Model& model, const double* p, const double* x0, const TimeGrid& grid, const double* u,
                       Rk4Workspace& ws, bool with_jacobians = false);
void rk4_adjoint(const Model& model, const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                 double* grad_tau = nullptr, double* grad_x0 = nullptr);

}  // namespace attain
