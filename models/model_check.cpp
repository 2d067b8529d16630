#include "models/model_check.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <sstream>

#include "engine/problems/terminal_problem.hpp"

namespace attain {

bool ModelCheckReport::passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const DerivativeCheck& c) { return c.passed; });
}

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

DerivativeCheck named(std::string what) {
  DerivativeCheck c;
  c.what = std::move(what);
  return c;
}

// Compares analytic derivatives with central differences of `f` (R^k → R^r) in
// each input; `analytic(r, j)` is ∂f_r/∂z_j. The step is ε^(1/3)·max(1, |z_j|).
void compare(DerivativeCheck& c, std::vector<double> z, int outputs,
             const std::function<bool(const std::vector<double>&, std::vector<double>&)>& f,
             const std::function<double(int, int)>& analytic, const std::vector<std::string>& input_names) {
  std::vector<double> f0(outputs), fp(outputs), fm(outputs), fp2(outputs), fm2(outputs);
  if (!f(z, f0)) {
    c.note = "not finite at a check point (outside the model's domain?)";
    c.passed = false;
    return;
  }
  for (std::size_t j = 0; j < z.size(); ++j) {
    const double h = std::cbrt(kEps) * std::max(1.0, std::abs(z[j]));
    auto at = [&](double dz, std::vector<double>& out) {
      std::vector<double> w = z;
      w[j] += dz;
      return f(w, out);
    };
    if (!at(h, fp) || !at(-h, fm) || !at(2 * h, fp2) || !at(-2 * h, fm2)) continue;  // outside the domain
    for (int r = 0; r < outputs; ++r) {
      const double d1 = (fp[r] - fm[r]) / (2 * h), d2 = (fp2[r] - fm2[r]) / (4 * h);
      const double truncation = std::abs(d2 - d1) / 3.0;  // d1's error ≈ (d2 − d1)/3 for an O(h²) rule
      const double rounding = kEps * (std::abs(fp[r]) + std::abs(fm[r]) + std::abs(f0[r])) / h;
      const double allowed = 10.0 * (truncation + rounding) + 1e-14;
      const double err = std::abs(analytic(r, static_cast<int>(j)) - d1);
      ++c.compared;
      const double ratio = err / allowed;
      if (c.compared == 1) c.max_allowed = allowed;
      if (ratio > c.worst_ratio) {
        c.worst_ratio = ratio;
        c.max_error = err;
        c.max_allowed = allowed;
        std::ostringstream note;
        note << "worst: output " << r << " w.r.t. " << input_names[j] << " (derivative "
             << analytic(r, static_cast<int>(j)) << ", difference " << d1 << ")";
        c.note = note.str();
      }
    }
  }
  // Every point must pass; a point outside the model's domain (not finite) fails it.
  c.passed = c.passed && c.worst_ratio <= 1.0;
}

}  // namespace

ModelCheckReport check_model(const ModelPtr& model, int points, std::uint64_t seed) {
  const ModelInfo& info = model->info();
  const int n = info.num_states(), m = info.num_controls(), np = info.num_parameters();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), fraction(0.0, 1.0);
  const std::vector<double> p = info.default_parameters();
  std::vector<double> x_ref =
      info.example.x0.size() == static_cast<std::size_t>(n) ? info.example.x0 : std::vector<double>(n, 0.0);

  ModelCheckReport report;
  DerivativeCheck fx = named("df/dx (AD)"), fu = named("df/du (AD)"), ft = named("df/dt (AD)"),
                  fpar = named("df/dp (AD)");
  std::vector<std::string> xn, un, pn;
  for (const auto& s : info.states) xn.push_back(s.name);
  for (const auto& c : info.controls) un.push_back(c.name);
  for (const auto& q : info.parameters) pn.push_back(q.name);
  for (int k = 0; k < points; ++k) {
    std::vector<double> x(n), u(m);
    for (int i = 0; i < n; ++i) x[i] = x_ref[i] + 0.5 * unit(rng) * (1.0 + std::abs(x_ref[i]));
    for (int c = 0; c < m; ++c) {
      const double lo = info.controls[c].lower, hi = info.controls[c].upper;
      u[c] = std::isfinite(lo) && std::isfinite(hi) ? lo + fraction(rng) * (hi - lo) : unit(rng);
    }
    const double t = fraction(rng) * std::max(info.example.tau, 1e-3);
    std::vector<double> f(n), Jx(n * n), Ju(n * std::max(m, 1)), Jt(n), Jp(n * std::max(np, 1)), fx2(n * n);
    model->rhs_jacobian(t, x.data(), u.data(), p.data(), f.data(), Jx.data(), Ju.data(), Jt.data());
    model->rhs_parameter_jacobian(t, x.data(), u.data(), p.data(), f.data(), fx2.data(), Jp.data());
    auto finite = [](const std::vector<double>& v) {
      return std::all_of(v.begin(), v.end(), [](double a) { return std::isfinite(a); });
    };
    auto f_of_x = [&](const std::vector<double>& z, std::vector<double>& out) {
      model->rhs(t, z.data(), u.data(), p.data(), out.data());
      return finite(out);
    };
    auto f_of_u = [&](const std::vector<double>& z, std::vector<double>& out) {
      model->rhs(t, x.data(), z.data(), p.data(), out.data());
      return finite(out);
    };
    auto f_of_t = [&](const std::vector<double>& z, std::vector<double>& out) {
      model->rhs(z[0], x.data(), u.data(), p.data(), out.data());
      return finite(out);
    };
    auto f_of_p = [&](const std::vector<double>& z, std::vector<double>& out) {
      model->rhs(t, x.data(), u.data(), z.data(), out.data());
      return finite(out);
    };
    // The AD Jacobians are column-major n × k.
    compare(
        fx, x, n, f_of_x, [&](int r, int j) { return Jx[r + n * j]; }, xn);
    if (m > 0)
      compare(
          fu, u, n, f_of_u, [&](int r, int j) { return Ju[r + n * j]; }, un);
    compare(ft, {t}, n, f_of_t, [&](int r, int) { return Jt[r]; }, {"t"});
    if (np > 0)
      compare(
          fpar, p, n, f_of_p, [&](int r, int j) { return Jp[r + n * j]; }, pn);
  }
  // A model that declares itself autonomous reports ∂f/∂t = 0: a nonzero
  // difference then fails the t row, and this says why.
  if (!ft.passed) ft.note += "; if the model is declared autonomous, f depends on t after all";
  report.checks = {fx};
  if (m > 0) report.checks.push_back(fu);
  report.checks.push_back(ft);
  if (np > 0) report.checks.push_back(fpar);
  for (DerivativeCheck& c : report.checks)
    if (c.compared == 0 && c.passed) {
      c.passed = false;
      c.note = "nothing compared: every step left the model's domain";
    }

  // The RK4 adjoint: ∂J/∂u, ∂J/∂τ and ∂J/∂x0 of a small terminal problem.
  TerminalProblemData d;
  d.model = model;
  d.parameters = p;
  d.x0 = x_ref;
  d.target.resize(n);
  for (int i = 0; i < n; ++i) d.target[i] = x_ref[i] + 0.5 * unit(rng) * (1.0 + std::abs(x_ref[i]));
  d.grid.tau = std::max(info.example.tau, 1e-3);
  d.grid.intervals = 12;
  d.grid.steps_per_interval = 2;
  const TerminalProblem problem(d);
  std::vector<double> u(problem.num_variables());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double lo = problem.lower_bounds()[k], hi = problem.upper_bounds()[k];
    u[k] = std::isfinite(lo) && std::isfinite(hi) ? lo + fraction(rng) * (hi - lo) : unit(rng);
  }
  Rk4Workspace ws;
  std::vector<double> grad(u.size());
  double grad_tau = 0.0;
  const double J = problem.cost_gradient(u.data(), grad.data(), ws, &grad_tau);
  const std::vector<double> grad_x0(ws.costate.begin(), ws.costate.begin() + n);
  DerivativeCheck gu = named("dJ/du (RK4 adjoint)"), gt = named("dJ/dtau (RK4 adjoint)"),
                  gx = named("dJ/dx0 (RK4 adjoint)");
  if (!std::isfinite(J)) {
    for (auto* c : {&gu, &gt, &gx}) c->passed = false, c->note = "J is not finite at the check point";
  } else {
    Rk4Workspace w2;
    auto J_of_u = [&](const std::vector<double>& z, std::vector<double>& out) {
      out[0] = problem.cost(z.data(), w2);
      return std::isfinite(out[0]);
    };
    std::vector<std::string> names;
    for (int j = 0; j < d.grid.intervals; ++j)
      for (int c = 0; c < m; ++c) names.push_back(info.controls[c].name + "[" + std::to_string(j) + "]");
    compare(
        gu, u, 1, J_of_u, [&](int, int j) { return grad[j]; }, names);
    auto J_of_tau = [&](const std::vector<double>& z, std::vector<double>& out) {
      out[0] = problem.with_tau(z[0]).cost(u.data(), w2);
      return std::isfinite(out[0]);
    };
    compare(gt, {d.grid.tau}, 1, J_of_tau, [&](int, int) { return grad_tau; }, {"tau"});
    auto J_of_x0 = [&](const std::vector<double>& z, std::vector<double>& out) {
      TerminalProblemData e = d;
      e.x0 = z;
      out[0] = TerminalProblem(e).cost(u.data(), w2);
      return std::isfinite(out[0]);
    };
    compare(
        gx, d.x0, 1, J_of_x0, [&](int, int j) { return grad_x0[j]; }, xn);
  }
  report.checks.insert(report.checks.end(), {gu, gt, gx});
  return report;
}

}  // namespace attain
