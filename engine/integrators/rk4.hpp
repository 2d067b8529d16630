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
#pragma once

#include "engine/integrators/rk4_types.hpp"
#include "engine/model/model.hpp"

namespace attain {

// Integrates x' = f(t, x, u, p) from x0 under the controls u (interval-major:
// u[j*m + c] is control c on interval j). Fills ws.nodes and ws.slopes, and with
// `with_jacobians` the stage Jacobians that rk4_adjoint needs.
Rk4Result rk4_simulate(const Model& model, const double* p, const double* x0,
                       const TimeGrid& grid, const double* u, Rk4Workspace& ws,
                       bool with_jacobians = false);

// Reverse sweep after rk4_simulate(..., with_jacobians = true) on the same grid.
// It reads only the workspace (trajectory, slopes, stage Jacobians). lambda_final is
// ∂J/∂x(τ). Writes ∂J/∂u (size N*m) to grad_u, and optionally ∂J/∂τ and
// ∂J/∂x0 (size n). Fills ws.costate.
void rk4_adjoint(const Model& model, const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws, double* grad_u,
                 double* grad_tau = nullptr, double* grad_x0 = nullptr);

}  // namespace attain
