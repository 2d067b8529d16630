#include "engine/integrators/rk4.hpp"

#include <algorithm>
#include <cmath>

namespace attain {

void Rk4Workspace::resize(int n, int m, int steps) {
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
                       const TimeGrid& grid, const double* u, Rk4Workspace& ws) {
  const int n = model.num_states();
  const int m = model.num_controls();
  const int steps = grid.steps();
  const int s = grid.steps_per_interval;
  const double h = grid.step();
  ws.resize(n, m, steps);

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

    model.rhs(t, x, uj, p, k1);
    for (int i = 0; i < n; ++i) X[i] = x[i] + 0.5 * h * k1[i];
    model.rhs(tm, X, uj, p, k2);
    for (int i = 0; i < n; ++i) X[i] = x[i] + 0.5 * h * k2[i];
    model.rhs(tm, X, uj, p, k3);
    for (int i = 0; i < n; ++i) X[i] = x[i] + h * k3[i];
    model.rhs(te, X, uj, p, k4);
    bool finite = true;
    for (int i = 0; i < n; ++i) {
      xn[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
      finite = finite && std::isfinite(xn[i]);
    }
    if (!finite) {
      result.finite = false;
      result.failed_step = k;
      // Leave the rest of the trajectory defined (NaN) so callers never read stale data.
      std::fill(ws.nodes.begin() + static_cast<std::ptrdiff_t>(k + 1) * n, ws.nodes.end(),
                std::nan(""));
      return result;
    }
  }
  return result;
}

namespace {

// Adds the contribution of one stage k_i = f(T_i, X_i, u) to the adjoints.
// kb: adjoint of k_i. Writes Xb = f_xᵀ kb, accumulates f_uᵀ kb into gu, and
// returns kb · f_t (the sensitivity to the stage time).
double stage_adjoint(const Model& model, double T, const double* X, const double* uj,
                     const double* p, const double* kb, Rk4Workspace& ws, double* Xb,
                     double* gu, int m) {
  double* wu = ws.fu.data();
  const double tdot = model.rhs_vjp(T, X, uj, p, kb, Xb, wu);
  for (int c = 0; c < m; ++c) gu[c] += wu[c];
  return tdot;
}

}  // namespace

void rk4_adjoint(const Model& model, const double* p, const TimeGrid& grid, const double* u,
                 const double* lambda_final, Rk4Workspace& ws, double* grad_u, double* grad_tau,
                 double* grad_x0) {
  const int n = model.num_states();
  const int m = model.num_controls();
  const int steps = grid.steps();
  const int s = grid.steps_per_interval;
  const double h = grid.step();

  std::fill(grad_u, grad_u + static_cast<std::size_t>(grid.intervals) * m, 0.0);
  double* lam = ws.lam.data();
  double* xbar = ws.xbar.data();
  double* kb1 = ws.kbar.data();
  double* kb2 = kb1 + n;
  double* kb3 = kb2 + n;
  double* kb4 = kb3 + n;
  double* X = ws.stage.data();
  double* XbS = ws.stage_bar.data();  // adjoint of the current stage's state

  std::copy(lambda_final, lambda_final + n, lam);
  std::copy(lam, lam + n, ws.costate.begin() + static_cast<std::ptrdiff_t>(steps) * n);
  double hbar = 0.0;  // ∂J/∂h

  for (int k = steps - 1; k >= 0; --k) {
    const double* x = ws.nodes.data() + static_cast<std::size_t>(k) * n;
    const double* k1 = ws.slopes.data() + static_cast<std::size_t>(k) * 4 * n;
    const double* k2 = k1 + n;
    const double* k3 = k2 + n;
    const double* k4 = k3 + n;
    const double* uj = u + static_cast<std::size_t>(k / s) * m;
    double* gu = grad_u + static_cast<std::size_t>(k / s) * m;

    // x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
    for (int i = 0; i < n; ++i) {
      hbar += lam[i] * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
      kb1[i] = h / 6.0 * lam[i];
      kb2[i] = h / 3.0 * lam[i];
      kb3[i] = h / 3.0 * lam[i];
      kb4[i] = h / 6.0 * lam[i];
      xbar[i] = lam[i];
    }
    // Stage 4: X4 = x + h k3 at t + h.
    for (int i = 0; i < n; ++i) X[i] = x[i] + h * k3[i];
    hbar += (k + 1) * stage_adjoint(model, (k + 1) * h, X, uj, p, kb4, ws, XbS, gu, m);
    for (int i = 0; i < n; ++i) {
      xbar[i] += XbS[i];
      kb3[i] += h * XbS[i];
      hbar += XbS[i] * k3[i];
    }
    // Stage 3: X3 = x + h/2 k2 at t + h/2.
    for (int i = 0; i < n; ++i) X[i] = x[i] + 0.5 * h * k2[i];
    hbar += (k + 0.5) * stage_adjoint(model, (k + 0.5) * h, X, uj, p, kb3, ws, XbS, gu, m);
    for (int i = 0; i < n; ++i) {
      xbar[i] += XbS[i];
      kb2[i] += 0.5 * h * XbS[i];
      hbar += 0.5 * XbS[i] * k2[i];
    }
    // Stage 2: X2 = x + h/2 k1 at t + h/2.
    for (int i = 0; i < n; ++i) X[i] = x[i] + 0.5 * h * k1[i];
    hbar += (k + 0.5) * stage_adjoint(model, (k + 0.5) * h, X, uj, p, kb2, ws, XbS, gu, m);
    for (int i = 0; i < n; ++i) {
      xbar[i] += XbS[i];
      kb1[i] += 0.5 * h * XbS[i];
      hbar += 0.5 * XbS[i] * k1[i];
    }
    // Stage 1: X1 = x at t.
    hbar += k * stage_adjoint(model, k * h, x, uj, p, kb1, ws, XbS, gu, m);
    for (int i = 0; i < n; ++i) lam[i] = xbar[i] + XbS[i];
    std::copy(lam, lam + n, ws.costate.begin() + static_cast<std::ptrdiff_t>(k) * n);
  }
  if (grad_tau != nullptr) *grad_tau = hbar / steps;  // h = τ / steps
  if (grad_x0 != nullptr) std::copy(lam, lam + n, grad_x0);
}

}  // namespace attain
