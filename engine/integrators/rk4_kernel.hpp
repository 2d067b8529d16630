// The RK4 forward sweep as a template over how one stage is evaluated, so that
// the compiled integrator (rk4_compiled.hpp) can instantiate it with the model's
// right-hand side inlined and its dimensions known at compile time (no virtual
// call per stage). The generic integrator (rk4.cpp) instantiates the same code
// with virtual calls.
#pragma once

#include <algorithm>
#include <cmath>

#include "engine/integrators/rk4_types.hpp"

namespace attain {

// eval(t, X, u, f) writes f = f(t, X, u); eval_jac(t, X, u, f, J) also writes
// J = [f_x | f_u | f_t], column-major n × (n+m+1), or [f_x | f_u] when kTime is
// false (an autonomous model: f_t = 0 is neither stored nor read back). Nc > 0: n
// known at compile time.
template <bool kTime>
constexpr std::size_t rk4_jacobian_size(int n, int m) {
  return static_cast<std::size_t>(n) * (n + m + (kTime ? 1 : 0));
}

template <int Nc, bool kTime = true, class Eval, class EvalJac>
Rk4Result rk4_forward_kernel(int n_runtime, int m, const Eval& eval, const EvalJac& eval_jac, const double* x0,
                             const TimeGrid& grid, const double* u, Rk4Workspace& ws, bool with_jacobians) {
  const int n = Nc > 0 ? Nc : n_runtime;
  const int steps = grid.steps();
  const int s = grid.steps_per_interval;
  const double h = grid.step();
  ws.resize(n, m, steps, with_jacobians);
  const std::size_t jac_size = rk4_jacobian_size<kTime>(n, m);

  std::copy(x0, x0 + n, ws.nodes.begin());
  double* X = ws.stage.data();
  Rk4Result result;
  for (int k = 0; k < steps; ++k) {
    const double* x = ws.nodes.data() + static_cast<std::size_t>(k) * n;
    double* xn = ws.nodes.data() + static_cast<std::size_t>(k + 1) * n;
    double* k1 = ws.slopes.data() + static_cast<std::size_t>(k) * 4 * n;
    double* k2 = k1 + n;
    double* k3 = k2 + n;
    double* k4 = k3 + n;
    const double* uj = u + static_cast<std::size_t>(k / s) * m;
    const double t = k * h;  // written as k*h, not accumulated, so ∂t/∂h = k exactly
    const double tm = (k + 0.5) * h;
    const double te = (k + 1) * h;
    double* J = with_jacobians ? ws.jacobians.data() + static_cast<std::size_t>(k) * 4 * jac_size : nullptr;
    auto stage = [&](int i, double ti, const double* Xi, double* f) {
      if (with_jacobians)
        eval_jac(ti, Xi, uj, f, J + i * jac_size);
      else
        eval(ti, Xi, uj, f);
    };

    stage(0, t, x, k1);
    for (int i = 0; i < n; ++i) X[i] = x[i] + 0.5 * h * k1[i];
    stage(1, tm, X, k2);
    for (int i = 0; i < n; ++i) X[i] = x[i] + 0.5 * h * k2[i];
    stage(2, tm, X, k3);
    for (int i = 0; i < n; ++i) X[i] = x[i] + h * k3[i];
    stage(3, te, X, k4);
    bool finite = true;
    for (int i = 0; i < n; ++i) {
      xn[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      finite = finite && std::isfinite(xn[i]);
    }
    if (!finite) {
      result.finite = false;
      result.failed_step = k;
      // Leave the rest of the trajectory defined (NaN) so callers never read stale data.
      std::fill(ws.nodes.begin() + static_cast<std::ptrdiff_t>(k + 1) * n, ws.nodes.end(), std::nan(""));
      return result;
    }
  }
  return result;
}

// The reverse sweep of rk4_forward_kernel, from the stored stage Jacobians.
// Nc, Mc > 0: dimensions known at compile time, so the small loops unroll and
// the adjoint vectors live in registers. kTime as in rk4_forward_kernel.
template <int Nc, int Mc, bool kTime = true>
void rk4_adjoint_kernel(int n_runtime, int m_runtime, const TimeGrid& grid, const double* lambda_final,
                        Rk4Workspace& ws, double* grad_u, double* grad_tau, double* grad_x0) {
  const int n = Nc > 0 ? Nc : n_runtime;
  const int m = Mc > 0 ? Mc : m_runtime;
  const int steps = grid.steps();
  const int s = grid.steps_per_interval;
  const double h = grid.step();
  const std::size_t jac_size = rk4_jacobian_size<kTime>(n, m);

  // Fixed-size scratch when the sizes are known, the workspace's otherwise.
  constexpr int kFixed = Nc > 0 ? Nc : 1;
  double lam_f[kFixed], xbar_f[kFixed], kb_f[4 * kFixed], xb_f[kFixed];
  double* lam = Nc > 0 ? lam_f : ws.lam.data();
  double* xbar = Nc > 0 ? xbar_f : ws.xbar.data();
  double* kb1 = Nc > 0 ? kb_f : ws.kbar.data();
  double* kb2 = kb1 + n;
  double* kb3 = kb2 + n;
  double* kb4 = kb3 + n;
  double* xb = Nc > 0 ? xb_f : ws.stage_bar.data();  // adjoint of the current stage's state

  std::fill(grad_u, grad_u + static_cast<std::size_t>(grid.intervals) * m, 0.0);
  std::copy(lambda_final, lambda_final + n, lam);
  std::copy(lam, lam + n, ws.costate.begin() + static_cast<std::ptrdiff_t>(steps) * n);
  double hbar = 0.0;  // ∂J/∂h

  // One stage k_i = f(T_i, X_i, u), Jacobian Js = [f_x | f_u | f_t]: xb = f_xᵀ kb,
  // gu += f_uᵀ kb; returns kb · f_t (0 for an autonomous model).
  auto stage = [&](const double* Js, const double* kb, double* gu) {
    for (int j = 0; j < n; ++j) {
      const double* col = Js + static_cast<std::size_t>(n) * j;
      double acc = 0.0;
      for (int i = 0; i < n; ++i) acc += col[i] * kb[i];
      xb[j] = acc;
    }
    for (int c = 0; c < m; ++c) {
      const double* col = Js + static_cast<std::size_t>(n) * (n + c);
      double acc = 0.0;
      for (int i = 0; i < n; ++i) acc += col[i] * kb[i];
      gu[c] += acc;
    }
    double tdot = 0.0;
    if constexpr (kTime) {
      const double* ft = Js + static_cast<std::size_t>(n) * (n + m);
      for (int i = 0; i < n; ++i) tdot += ft[i] * kb[i];
    }
    return tdot;
  };

  for (int k = steps - 1; k >= 0; --k) {
    const double* k1 = ws.slopes.data() + static_cast<std::size_t>(k) * 4 * n;
    const double* k2 = k1 + n;
    const double* k3 = k2 + n;
    const double* k4 = k3 + n;
    double* gu = grad_u + static_cast<std::size_t>(k / s) * m;
    const double* J = ws.jacobians.data() + static_cast<std::size_t>(k) * 4 * jac_size;

    // x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
    double h_out = 0.0, h_stage = 0.0, h_time = 0.0;  // parts of ∂J/∂h from this step
    for (int i = 0; i < n; ++i) {
      h_out += lam[i] * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      kb1[i] = h / 6.0 * lam[i];
      kb2[i] = h / 3.0 * lam[i];
      kb3[i] = h / 3.0 * lam[i];
      kb4[i] = h / 6.0 * lam[i];
      xbar[i] = lam[i];
    }
    // Stage 4: X4 = x + h k3 at t + h.
    h_time += (k + 1) * stage(J + 3 * jac_size, kb4, gu);
    for (int i = 0; i < n; ++i) {
      xbar[i] += xb[i];
      kb3[i] += h * xb[i];
      h_stage += xb[i] * k3[i];
    }
    // Stage 3: X3 = x + h/2 k2 at t + h/2.
    h_time += (k + 0.5) * stage(J + 2 * jac_size, kb3, gu);
    for (int i = 0; i < n; ++i) {
      xbar[i] += xb[i];
      kb2[i] += 0.5 * h * xb[i];
      h_stage += 0.5 * xb[i] * k2[i];
    }
    // Stage 2: X2 = x + h/2 k1 at t + h/2.
    h_time += (k + 0.5) * stage(J + jac_size, kb2, gu);
    for (int i = 0; i < n; ++i) {
      xbar[i] += xb[i];
      kb1[i] += 0.5 * h * xb[i];
      h_stage += 0.5 * xb[i] * k1[i];
    }
    // Stage 1: X1 = x at t.
    h_time += k * stage(J, kb1, gu);
    for (int i = 0; i < n; ++i) lam[i] = xbar[i] + xb[i];
    std::copy(lam, lam + n, ws.costate.begin() + static_cast<std::ptrdiff_t>(k) * n);
    hbar += h_out / 6.0 + h_stage + h_time;
  }
  if (grad_tau != nullptr) *grad_tau = hbar / steps;  // h = τ / steps
  if (grad_x0 != nullptr) std::copy(lam, lam + n, grad_x0);
}

// The reverse sweep of rk4_adjoint_kernel for R seeds at once: row r of `seeds`
// (R × n, row-major) is ∂J_r/∂x(τ), and row r of grad_u (R × N·m, row-major)
// gets ∂J_r/∂u, in the same arithmetic as R separate sweeps. What the residual
// Jacobian of a terminal problem needs (R = n rows of ∂x(τ)/∂u): one sweep's
// dependency chain (λ through the four stages of each step) is latency-bound,
// and R independent chains side by side fill the pipeline. Neither ∂J/∂τ nor
// the costate is computed.
template <int Nc, int Mc, bool kTime, int R>
void rk4_adjoint_rows_kernel(const TimeGrid& grid, const double* seeds, Rk4Workspace& ws, double* grad_u) {
  static_assert(Nc > 0 && Mc >= 0 && R > 0, "the rows kernel needs its sizes at compile time");
  constexpr int n = Nc, m = Mc;
  const int steps = grid.steps();
  const int s = grid.steps_per_interval;
  const double h = grid.step();
  const std::size_t V = static_cast<std::size_t>(grid.intervals) * m;
  constexpr std::size_t jac_size = rk4_jacobian_size<kTime>(n, m);

  double lam[R][n], xbar[R][n], kb1[R][n], kb2[R][n], kb3[R][n], kb4[R][n], xb[R][n];
  for (int r = 0; r < R; ++r) {
    std::fill(grad_u + r * V, grad_u + (r + 1) * V, 0.0);
    for (int i = 0; i < n; ++i) lam[r][i] = seeds[r * n + i];
  }
  // xb[r] = f_xᵀ kb[r], gu[r] += f_uᵀ kb[r] for one stage Jacobian Js.
  auto stage = [&](const double* Js, const double(&kb)[R][n], std::size_t j) {
    for (int c = 0; c < n; ++c) {
      const double* col = Js + static_cast<std::size_t>(n) * c;
      for (int r = 0; r < R; ++r) {
        double acc = 0.0;
        for (int i = 0; i < n; ++i) acc += col[i] * kb[r][i];
        xb[r][c] = acc;
      }
    }
    for (int c = 0; c < m; ++c) {
      const double* col = Js + static_cast<std::size_t>(n) * (n + c);
      for (int r = 0; r < R; ++r) {
        double acc = 0.0;
        for (int i = 0; i < n; ++i) acc += col[i] * kb[r][i];
        grad_u[r * V + j + c] += acc;
      }
    }
  };
  for (int k = steps - 1; k >= 0; --k) {
    const std::size_t j = static_cast<std::size_t>(k / s) * m;
    const double* J = ws.jacobians.data() + static_cast<std::size_t>(k) * 4 * jac_size;
    for (int r = 0; r < R; ++r)
      for (int i = 0; i < n; ++i) {
        kb1[r][i] = h / 6.0 * lam[r][i];
        kb2[r][i] = h / 3.0 * lam[r][i];
        kb3[r][i] = h / 3.0 * lam[r][i];
        kb4[r][i] = h / 6.0 * lam[r][i];
        xbar[r][i] = lam[r][i];
      }
    stage(J + 3 * jac_size, kb4, j);
    for (int r = 0; r < R; ++r)
      for (int i = 0; i < n; ++i) {
        xbar[r][i] += xb[r][i];
        kb3[r][i] += h * xb[r][i];
      }
    stage(J + 2 * jac_size, kb3, j);
    for (int r = 0; r < R; ++r)
      for (int i = 0; i < n; ++i) {
        xbar[r][i] += xb[r][i];
        kb2[r][i] += 0.5 * h * xb[r][i];
      }
    stage(J + jac_size, kb2, j);
    for (int r = 0; r < R; ++r)
      for (int i = 0; i < n; ++i) {
        xbar[r][i] += xb[r][i];
        kb1[r][i] += 0.5 * h * xb[r][i];
      }
    stage(J, kb1, j);
    for (int r = 0; r < R; ++r)
      for (int i = 0; i < n; ++i) lam[r][i] = xbar[r][i] + xb[r][i];
  }
}

}  // namespace attain
