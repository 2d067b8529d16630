#include "sweeps/time_sweep/polish.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/integrators/cvodes_sensitivity.hpp"
#include "sweeps/time_sweep/switching_structure.hpp"

namespace attain {

void PolishOptions::validate() const {
  auto positive_small = [](double v, const char* field) {
    if (!(v > 0.0 && v < 1e-3)) throw InputError(field, "must be in (0, 1e-3), got " + std::to_string(v));
  };
  positive_small(rtol, "polish.rtol");
  positive_small(atol, "polish.atol");
  positive_small(certify_rtol, "polish.certify_rtol");
  if (max_iterations < 1) throw InputError("polish.max_iterations", "must be at least 1");
}

namespace {

// One control's bang-bang sequence: values[k] holds between times[k−1] and times[k].
struct Sequence {
  std::vector<double> values;
  std::vector<double> times;
};

// The per-control sequences merged into one control, switches in time order (a
// tie keeps the lower control first). order[k]: which unknown the merged switch k is.
BangBangControl merge(const std::vector<Sequence>& seq, double tau, std::vector<int>* order) {
  struct Event {
    double t;
    int control, unknown, index;
  };
  std::vector<Event> events;
  int unknown = 0;
  for (int j = 0; j < static_cast<int>(seq.size()); ++j)
    for (int k = 0; k < static_cast<int>(seq[j].times.size()); ++k) events.push_back({seq[j].times[k], j, unknown++, k});
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  BangBangControl c;
  c.num_controls = static_cast<int>(seq.size());
  c.tau = tau;
  std::vector<double> u(seq.size());
  for (std::size_t j = 0; j < seq.size(); ++j) u[j] = seq[j].values.front();
  c.arc_values = u;
  if (order != nullptr) order->clear();
  for (const Event& e : events) {
    u[e.control] = seq[e.control].values[e.index + 1];
    c.switch_times.push_back(e.t);
    c.switch_control.push_back(e.control);
    c.arc_values.insert(c.arc_values.end(), u.begin(), u.end());
    if (order != nullptr) order->push_back(e.unknown);
  }
  return c;
}

std::vector<Sequence> split(const BangBangControl& c) {
  std::vector<Sequence> seq(c.num_controls);
  for (int j = 0; j < c.num_controls; ++j) seq[j].values.push_back(c.arc(0)[j]);
  for (int k = 0; k < c.num_switches(); ++k) {
    const int j = c.switch_control[k];
    seq[j].times.push_back(c.switch_times[k]);
    seq[j].values.push_back(c.arc(k + 1)[j]);
  }
  return seq;
}

std::vector<double> pack(const std::vector<Sequence>& seq, double tau) {
  std::vector<double> z;
  for (const auto& s : seq) z.insert(z.end(), s.times.begin(), s.times.end());
  z.push_back(tau);
  return z;
}

void unpack(const std::vector<double>& z, std::vector<Sequence>& seq, double& tau) {
  std::size_t at = 0;
  for (auto& s : seq)
    for (double& t : s.times) t = z[at++];
  tau = z[at];
}

// seq and tau set to the point z + α·dz.
void step_along(const std::vector<double>& z, const std::vector<double>& dz, double alpha, std::vector<Sequence>& seq,
                double& tau) {
  std::vector<double> point(z.size());
  for (std::size_t k = 0; k < z.size(); ++k) point[k] = z[k] + alpha * dz[k];
  unpack(point, seq, tau);
}

// The largest α ≤ 1 keeping every control's switches ordered within [0, τ] along z + α·dz.
double feasible_step(const std::vector<Sequence>& seq, const std::vector<double>& z, const std::vector<double>& dz) {
  const double tau = z.back(), dtau = dz.back();
  double alpha = 1.0;
  auto keep_nonnegative = [&](double gap, double dgap) {
    if (dgap < 0.0 && gap + dgap < 0.0) alpha = std::min(alpha, gap > 0.0 ? 0.9 * gap / -dgap : 0.0);
  };
  std::size_t at = 0;
  for (const auto& s : seq) {
    const std::size_t k = s.times.size();
    for (std::size_t i = 0; i <= k; ++i) {
      const double lo = i == 0 ? 0.0 : z[at + i - 1], dlo = i == 0 ? 0.0 : dz[at + i - 1];
      const double hi = i == k ? tau : z[at + i], dhi = i == k ? dtau : dz[at + i];
      keep_nonnegative(hi - lo, dhi - dlo);
    }
    at += k;
  }
  return alpha;
}

// Arcs shorter than `eps` removed: a switch at 0 or τ, or two switches of one control that met.
bool drop_vanished_arcs(std::vector<Sequence>& seq, double tau, double eps) {
  bool changed = false;
  for (auto& s : seq) {
    for (bool again = true; again;) {
      again = false;
      const std::size_t k = s.times.size();
      if (k > 0 && s.times.front() < eps) {
        s.times.erase(s.times.begin());
        s.values.erase(s.values.begin());
        again = changed = true;
      } else if (k > 0 && tau - s.times.back() < eps) {
        s.times.pop_back();
        s.values.pop_back();
        again = changed = true;
      } else {
        for (std::size_t i = 0; i + 1 < k; ++i)
          if (s.times[i + 1] - s.times[i] < eps) {
            s.times.erase(s.times.begin() + i, s.times.begin() + i + 2);
            s.values.erase(s.values.begin() + i + 1, s.values.begin() + i + 3);
            again = changed = true;
            break;
          }
      }
    }
  }
  return changed;
}

// The shortest arc that can go (the first or last of a control, or a pulse between
// two of its switches) removed; false when no control switches.
bool drop_shortest_arc(std::vector<Sequence>& seq, double tau) {
  double shortest = INFINITY;
  for (const auto& s : seq) {
    const std::size_t k = s.times.size();
    if (k == 0) continue;
    shortest = std::min({shortest, s.times.front(), tau - s.times.back()});
    for (std::size_t i = 0; i + 1 < k; ++i) shortest = std::min(shortest, s.times[i + 1] - s.times[i]);
  }
  if (!std::isfinite(shortest)) return false;
  // Every arc no longer than the shortest goes (ties are one decision).
  return drop_vanished_arcs(seq, tau, shortest * (1.0 + 1e-12) + 1e-300);
}

struct Evaluation {
  IntegrationStatus status;
  Eigen::VectorXd r;
  Eigen::MatrixXd jac;  // in unknown order
  double norm = INFINITY;
};

Evaluation evaluate(const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq, double tau,
                    bool with_jacobian, std::vector<double>* x_final = nullptr) {
  std::vector<int> order;
  const BangBangControl c = merge(seq, tau, &order);
  const int rows = problem.num_residuals(), K = c.num_switches();
  Evaluation e;
  e.r.resize(rows);
  std::vector<double> jac(with_jacobian ? static_cast<std::size_t>(rows) * (K + 1) : 0);
  if (x_final != nullptr) x_final->resize(problem.model().num_states());
  e.status = problem.residual(c, e.r.data(), with_jacobian ? jac.data() : nullptr,
                              x_final != nullptr ? x_final->data() : nullptr);
  if (!e.status.ok) return e;
  e.norm = e.r.norm();
  if (with_jacobian) {
    e.jac.resize(rows, K + 1);
    for (int i = 0; i < rows; ++i) {
      for (int k = 0; k < K; ++k) e.jac(i, order[k]) = jac[i * (K + 1) + k];
      e.jac(i, K) = jac[i * (K + 1) + K];
    }
  }
  return e;
}

struct NewtonOutcome {
  bool ok = false;
  std::string why;
  int iterations = 0;
  Evaluation last;
};

// Gauss–Newton on r(z) = 0 (minimum-norm steps when there are more unknowns than
// equations), damped to keep each control's switches ordered, with backtracking
// on ‖r‖. τ may be held fixed (the shorter-τ check).
NewtonOutcome gauss_newton(const SwitchingTimeProblem& problem, std::vector<Sequence>& seq, double& tau,
                           bool fix_tau, int max_iterations, double tolerance) {
  NewtonOutcome out;
  Evaluation e = evaluate(problem, seq, tau, true);
  for (;; ++out.iterations) {
    if (!e.status.ok) {
      out.why = e.status.message;
      out.last = e;
      return out;
    }
    if (e.norm <= tolerance || out.iterations >= max_iterations) break;
    const Eigen::MatrixXd A = fix_tau ? Eigen::MatrixXd(e.jac.leftCols(e.jac.cols() - 1)) : e.jac;
    if (A.cols() == 0) break;
    Eigen::VectorXd step = -A.completeOrthogonalDecomposition().solve(e.r);
    std::vector<double> z = pack(seq, tau), dz(z.size(), 0.0);
    for (int k = 0; k < step.size(); ++k) dz[k] = step[k];
    double alpha = feasible_step(seq, z, dz);
    bool improved = false;
    // A Gauss–Newton direction that needs a step below 1e-4 is not worth following.
    for (; alpha > 1e-4; alpha *= 0.5) {
      std::vector<Sequence> seq_trial = seq;
      double tau_trial = tau;
      step_along(z, dz, alpha, seq_trial, tau_trial);
      if (!(tau_trial > 0.0)) continue;
      Evaluation t = evaluate(problem, seq_trial, tau_trial, true);
      if (t.status.ok && t.norm < (1.0 - 1e-4 * alpha) * e.norm) {
        // A least-squares solve (tolerance 0) ends once ‖r‖ stops falling by 10⁻⁶.
        if (tolerance == 0.0 && t.norm > (1.0 - 1e-6) * e.norm) max_iterations = out.iterations + 1;
        seq = std::move(seq_trial);
        tau = tau_trial;
        e = std::move(t);
        improved = true;
        break;
      }
    }
    // No step of this direction lowers ‖r‖ any more: at the floor the integrator's
    // accuracy sets, or stuck.
    if (!improved) break;
    double largest = 0.0;
    for (double d : dz) largest = std::max(largest, std::abs(alpha * d));
    if (largest <= 1e-15 * std::max(1.0, tau)) break;
  }
  out.ok = e.norm <= tolerance * 1e3;  // the floor is the integration's accuracy
  if (!out.ok) {
    std::ostringstream why;
    why << "the switching-time equations stop at a distance " << e.norm << " from the target after "
        << out.iterations << " Gauss-Newton iterations";
    out.why = why.str();
  }
  out.last = std::move(e);
  return out;
}

// ∇²_z (μᵀ r) by forward differences of the exact Jᵀμ (K + 1 more integrations).
// Half the distance from unknown k to its neighbours (the control's switches
// before and after it, 0 and τ): a difference step that stays inside keeps the order.
double room_around(const std::vector<Sequence>& seq, double tau, int k) {
  int at = 0;
  double last_switch = 0.0;
  for (const auto& s : seq) {
    const int n = static_cast<int>(s.times.size());
    if (k < at + n) {
      const int i = k - at;
      const double lo = i == 0 ? 0.0 : s.times[i - 1], hi = i + 1 == n ? tau : s.times[i + 1];
      return 0.5 * std::min(s.times[i] - lo, hi - s.times[i]);
    }
    if (n > 0) last_switch = std::max(last_switch, s.times.back());
    at += n;
  }
  return 0.5 * (tau - last_switch);  // τ itself, after every switch
}

// ∇²_z (μᵀ r) by central differences of the exact Jᵀμ (2(K + 1) more integrations).
// The step, 1e-5 τ or less, balances the integration's noise (~1e-12 / h) against
// the differences' own error (~h²).
bool lagrangian_hessian(const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq, double tau,
                        const Evaluation& /*e*/, const Eigen::VectorXd& mu, Eigen::MatrixXd& H) {
  const std::vector<double> z = pack(seq, tau);
  const int u = static_cast<int>(z.size());
  H.resize(u, u);
  for (int k = 0; k < u; ++k) {
    const double h = std::min(1e-5 * tau, room_around(seq, tau, k));
    if (!(h > 0.0)) return false;
    Eigen::VectorXd g[2];
    for (int side = 0; side < 2; ++side) {
      std::vector<double> zk = z;
      zk[k] += side == 0 ? h : -h;
      std::vector<Sequence> sk = seq;
      double tk = tau;
      unpack(zk, sk, tk);
      const Evaluation ek = evaluate(problem, sk, tk, true);
      if (!ek.status.ok) return false;
      g[side] = ek.jac.transpose() * mu;
    }
    H.col(k) = (g[0] - g[1]) / (2.0 * h);
  }
  H = 0.5 * (H + H.transpose()).eval();
  return true;
}

// min τ subject to r(s, τ) = 0 when the structure has more unknowns than equations
// (a manifold of solutions): Newton on the KKT conditions e_τ + Jᵀμ = 0, r = 0,
// from a feasible point, with the Lagrangian's Hessian by differences of Jᵀμ.
NewtonOutcome kkt_newton(const SwitchingTimeProblem& problem, std::vector<Sequence>& seq, double& tau,
                         int max_iterations, double tolerance, Eigen::VectorXd& mu) {
  NewtonOutcome out;
  Evaluation e = evaluate(problem, seq, tau, true);
  if (!e.status.ok) {
    out.why = e.status.message;
    out.last = std::move(e);
    return out;
  }
  const int u = static_cast<int>(e.jac.cols()), rows = static_cast<int>(e.jac.rows());
  Eigen::VectorXd e_tau = Eigen::VectorXd::Zero(u);
  e_tau[u - 1] = 1.0;
  mu = e.jac.transpose().completeOrthogonalDecomposition().solve(-e_tau);
  auto kkt_norm = [&](const Evaluation& ev, const Eigen::VectorXd& m) {
    return std::hypot((e_tau + ev.jac.transpose() * m).norm(), ev.norm / tolerance * 1e-12);
  };
  double F = e.status.ok ? kkt_norm(e, mu) : INFINITY;
  for (; out.iterations < max_iterations && e.status.ok; ++out.iterations) {
    if (F <= 1e-11) break;
    Eigen::MatrixXd H;
    if (!lagrangian_hessian(problem, seq, tau, e, mu, H)) break;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(u + rows, u + rows);
    A.topLeftCorner(u, u) = H;
    A.topRightCorner(u, rows) = e.jac.transpose();
    A.bottomLeftCorner(rows, u) = e.jac;
    Eigen::VectorXd b(u + rows);
    b.head(u) = -(e_tau + e.jac.transpose() * mu);
    b.tail(rows) = -e.r;
    const Eigen::VectorXd step = A.fullPivLu().solve(b);
    std::vector<double> z = pack(seq, tau), dz(step.data(), step.data() + u);
    double alpha = feasible_step(seq, z, dz);
    bool improved = false;
    for (; alpha > 1e-6; alpha *= 0.5) {
      std::vector<Sequence> seq_trial = seq;
      double tau_trial = tau;
      step_along(z, dz, alpha, seq_trial, tau_trial);
      if (!(tau_trial > 0.0)) continue;
      Evaluation t = evaluate(problem, seq_trial, tau_trial, true);
      const Eigen::VectorXd mu_trial = mu + alpha * step.tail(rows);
      if (!t.status.ok) continue;
      const double F_trial = kkt_norm(t, mu_trial);
      if (F_trial < F) {
        seq = std::move(seq_trial);
        tau = tau_trial;
        e = std::move(t);
        mu = mu_trial;
        F = F_trial;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  out.ok = e.status.ok && e.norm <= tolerance * 1e3 && (e_tau + e.jac.transpose() * mu).norm() <= 1e-8;
  if (!out.ok) {
    std::ostringstream why;
    why << "the structure has more switching times than the target needs, and the least time on their "
           "solution set was not found (distance " << e.norm << ", stationarity "
        << (e_tau + e.jac.transpose() * mu).norm() << " after " << out.iterations << " iterations)";
    out.why = e.status.ok ? why.str() : e.status.message;
  }
  out.last = std::move(e);
  return out;
}

double norm_scale(const TerminalProblemData& d) {
  double s = 1.0;
  for (double v : d.x0) s = std::max(s, std::abs(v));
  for (double v : d.target) s = std::max(s, std::abs(v));
  return s;
}

void certify(const TerminalProblemData& d, const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq,
             double tau, const Evaluation& e, const std::vector<double>& x_polish, const PolishOptions& options,
             PolishCertificate& cert) {
  const Model& model = *d.model;
  const int n = model.num_states(), m = model.num_controls();
  const BangBangControl c = merge(seq, tau, nullptr);
  const double scale = norm_scale(d);
  std::vector<std::string> failures;

  // 1. An independent integration: CVODES, restarted at every switch.
  CvodesOptions cv;
  cv.rtol = options.certify_rtol;
  cv.atol = options.certify_rtol * 1e-2;
  cv.max_steps = 5000000;
  // Adams for a non-stiff model (at 1e-12 BDF's order 5 leaves errors near 1e-10).
  cv.bdf = model.info().stiffness == Stiffness::kStiff;
  cv.newton = cv.bdf;
  {
    std::ostringstream name;
    name << "CVODES " << (cv.bdf ? "BDF" : "Adams") << ", rtol " << cv.rtol << ", atol " << cv.atol << ", restarted at every switch";
    cert.integrator = name.str();
  }
  std::vector<double> x_cv(n);
  try {
    CvodesSensitivityIntegrator integrator(d.model.dynamics(), {}, cv);
    const IntegrationStatus s = integrator.integrate(d.parameters.data(), d.x0.data(), c.as_input(), {tau}, x_cv.data(), nullptr);
    if (!s.ok) failures.push_back("the independent integration failed: " + s.message);
  } catch (const std::exception& ex) {
    failures.push_back(std::string("the independent integration failed: ") + ex.what());
  }
  double dist = 0.0, diff = 0.0;
  const std::vector<double> w = d.weights.empty() ? std::vector<double>(n, 1.0) : d.weights;
  for (int i = 0; i < n; ++i) {
    dist += std::pow(w[i] * (x_cv[i] - d.target[i]), 2);
    diff += std::pow(x_cv[i] - x_polish[i], 2);
  }
  cert.independent_distance = std::sqrt(dist);
  cert.integrator_difference = std::sqrt(diff);
  if (!(cert.independent_distance <= 1e-8 * scale)) {
    std::ostringstream why;
    why << "the independent integration ends " << cert.independent_distance << " from the target";
    failures.push_back(why.str());
  }

  // 2. Conditioning of ∂r/∂(s, τ).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(e.jac);
  const Eigen::VectorXd sv = svd.singularValues();
  cert.singular_values.assign(sv.data(), sv.data() + sv.size());
  cert.unknowns = static_cast<int>(e.jac.cols());
  const double smax = sv.size() > 0 ? sv[0] : 0.0;
  cert.rank = 0;
  for (int k = 0; k < sv.size(); ++k)
    if (sv[k] > 1e-8 * smax) ++cert.rank;  // beyond a condition of 1e8, τ is not known to 1e-9
  cert.condition = sv.size() > 0 && sv[sv.size() - 1] > 0.0 ? smax / sv[sv.size() - 1] : INFINITY;

  // 3. The multiplier μ (Jᵀμ = −e_τ) and the costates it gives.
  const int rows = problem.num_residuals(), K = static_cast<int>(e.jac.cols()) - 1;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(K + 1);
  rhs[K] = -1.0;
  const Eigen::VectorXd mu_least = e.jac.transpose().completeOrthogonalDecomposition().solve(rhs);
  cert.multiplier_residual = (e.jac.transpose() * mu_least - rhs).norm();
  if (!(cert.multiplier_residual <= 1e-6))
    failures.push_back("no multiplier makes the switches stationary (residual " +
                       std::to_string(cert.multiplier_residual) + ")");

  // Isolated: with as many equations as unknowns, full rank; with more unknowns (a
  // manifold of solutions), full row rank and τ strictly least on the manifold: the
  // Lagrangian's Hessian positive definite on J's null space.
  if (cert.unknowns <= rows) {
    cert.isolated = cert.rank == cert.unknowns;
  } else if (cert.rank == rows) {
    Eigen::MatrixXd H;
    if (lagrangian_hessian(problem, seq, tau, e, mu_least, H)) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> full(e.jac, Eigen::ComputeFullV);
      const Eigen::MatrixXd Z = full.matrixV().rightCols(cert.unknowns - rows);
      const Eigen::MatrixXd reduced = Z.transpose() * H * Z;
      cert.reduced_hessian_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(reduced).eigenvalues().minCoeff();
      // Above the differences' noise (about 1e-7 of ‖H‖), with a wide margin.
      cert.isolated = cert.reduced_hessian_min > 1e-4 * H.norm();
    }
  }
  if (!cert.isolated) {
    std::ostringstream why;
    why << "the switching-time equations have rank " << cert.rank << " for " << cert.unknowns << " unknowns";
    if (cert.unknowns > rows && std::isfinite(cert.reduced_hessian_min))
      why << " and tau is not strictly least on their solution set (reduced Hessian " << cert.reduced_hessian_min << ")";
    why << ": the solution is not isolated";
    failures.push_back(why.str());
  }

  constexpr int kSamples = 400;
  std::vector<double> times;
  for (int i = 0; i < kSamples; ++i) times.push_back(tau * i / kSamples);
  times.push_back(tau);  // exactly: Φ(τ, 0) is the last sample
  times.insert(times.end(), c.switch_times.begin(), c.switch_times.end());
  std::sort(times.begin(), times.end());
  TransitionSamples samples;
  const IntegrationStatus ts = problem.transition(c, times, samples);
  cert.sign_agreement.assign(m, 0.0);
  cert.worst_sign_violation.assign(m, 0.0);
  cert.switching_function_at_switches.assign(m, 0.0);
  cert.singular.assign(m, 0);
  if (!ts.ok || samples.t.size() != times.size() || samples.t.back() != tau) {
    failures.push_back("the costates could not be integrated: " + (ts.ok ? std::string("samples missing") : ts.message));
  } else {
    // ψ(t) = Φ(t,0)^{-T} Φ(τ,0)ᵀ W μ, so σ_j(t) = a_{t,j}ᵀ μ and ψᵀf = b_tᵀ μ with
    // a_{t,j} = (W Φ(τ,0) Φ(t,0)^{-1} ∂f/∂u_j) on the weighted states: linear in μ.
    const int S = static_cast<int>(samples.t.size());
    const Eigen::Map<const Eigen::MatrixXd> phi_tau(samples.phi.data() + static_cast<std::size_t>(S - 1) * n * n, n, n);
    Eigen::MatrixXd WPhi(rows, n);
    for (int k = 0; k < rows; ++k) {
      const int i = problem.residual_states()[k];
      WPhi.row(k) = w[i] * phi_tau.row(i);
    }
    std::vector<Eigen::MatrixXd> A(S);  // rows × m
    std::vector<Eigen::VectorXd> B(S);  // rows
    std::vector<int> arc_of(S);
    std::vector<double> dx(n), fx(n * n), fu(n * m), ft(n);
    bool time_varying = false;  // ∂f/∂t ≠ 0 somewhere: the Hamiltonian need not be constant
    for (int s = 0; s < S; ++s) {
      const double t = samples.t[s];
      int a = 0;
      while (a < c.num_switches() && c.switch_times[a] <= t) ++a;
      arc_of[s] = a;
      model.rhs_jacobian(t, samples.x.data() + static_cast<std::size_t>(s) * n, c.arc(a), d.parameters.data(),
                         dx.data(), fx.data(), fu.data(), ft.data());
      const Eigen::Map<const Eigen::MatrixXd> phi(samples.phi.data() + static_cast<std::size_t>(s) * n * n, n, n);
      const auto lu = phi.partialPivLu();
      for (double v : ft) time_varying = time_varying || v != 0.0;
      A[s] = WPhi * lu.solve(Eigen::Map<const Eigen::MatrixXd>(fu.data(), n, m));
      B[s] = WPhi * lu.solve(Eigen::Map<const Eigen::VectorXd>(dx.data(), n));
    }
    auto near_switch = [&](double t) {
      for (double sw : c.switch_times)
        if (std::abs(t - sw) <= 1e-9 * tau) return true;
      return false;
    };
    // +1: the control is on its lower bound, so σ_j ≥ 0 is required; −1: upper, σ_j ≤ 0.
    auto required_sign = [&](int s, int j) {
      const double u = c.arc(arc_of[s])[j];
      return std::abs(u - d.upper[j]) <= std::abs(u - d.lower[j]) ? -1.0 : 1.0;
    };
    // The candidates: the least-norm normal multiplier; when the target has more
    // equations than the structure has unknowns, μ is not unique (a one-dimensional
    // family is searched for one with the minimum principle's signs), and the
    // extremal may be abnormal (ψ0 = 0: Jᵀμ = 0, as on a tangential approach).
    const Eigen::JacobiSVD<Eigen::MatrixXd> left(e.jac, Eigen::ComputeFullU);
    const int nullity = rows - cert.rank;
    std::vector<std::pair<Eigen::VectorXd, bool>> candidates;  // μ, abnormal
    if (nullity == 1) {
      const Eigen::VectorXd v = left.matrixU().col(rows - 1);
      double lo = -INFINITY, hi = INFINITY;
      for (int s = 0; s < S; ++s) {
        if (near_switch(samples.t[s])) continue;
        for (int j = 0; j < m; ++j) {
          const double req = required_sign(s, j), g = req * A[s].col(j).dot(mu_least), h = req * A[s].col(j).dot(v);
          const double tol = 1e-9 * A[s].col(j).norm() * (1.0 + mu_least.norm());
          if (h > 0.0) lo = std::max(lo, (-tol - g) / h);
          else if (h < 0.0) hi = std::min(hi, (-tol - g) / h);
          else if (g < -tol) lo = INFINITY;
        }
      }
      if (lo <= hi) {
        const double c_mid = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi)
                             : std::isfinite(lo)                    ? lo + std::max(1.0, std::abs(lo))
                             : std::isfinite(hi)                    ? hi - std::max(1.0, std::abs(hi))
                                                                    : 0.0;
        // Only at a huge c: the abnormal multiplier ±v in disguise (tried below).
        if (std::abs(c_mid) <= 1e6 * (1.0 + mu_least.norm())) candidates.push_back({mu_least + c_mid * v, false});
      }
      candidates.push_back({mu_least, false});
      candidates.push_back({v, true});
      candidates.push_back({-v, true});
    } else {
      candidates.push_back({mu_least, false});
    }
    struct Check {
      std::vector<std::string> failures;
      std::vector<double> sigma, agreement, worst, at_switches, hamiltonian;
      std::vector<int> singular;
    };
    auto check = [&](const Eigen::VectorXd& mu, bool abnormal) {
      Check r;
      r.sigma.assign(static_cast<std::size_t>(S) * m, 0.0);
      r.agreement.assign(m, 1.0);
      r.worst.assign(m, 0.0);
      r.at_switches.assign(m, 0.0);
      r.singular.assign(m, 0);
      std::vector<double> sigma_max(m, 0.0), sigma_scale(m, 0.0);
      double h_dev = 0.0, h_scale = 0.0;
      for (int s = 0; s < S; ++s) {
        for (int j = 0; j < m; ++j) {
          const double sj = A[s].col(j).dot(mu);
          r.sigma[static_cast<std::size_t>(s) * m + j] = sj;
          sigma_max[j] = std::max(sigma_max[j], std::abs(sj));
          sigma_scale[j] = std::max(sigma_scale[j], A[s].col(j).norm() * mu.norm());
        }
        const double psif = B[s].dot(mu);
        h_dev = std::max(h_dev, std::abs((abnormal ? 0.0 : 1.0) + psif));
        h_scale = std::max(h_scale, abnormal ? B[s].norm() * mu.norm() : std::abs(psif));
      }
      r.hamiltonian = {abnormal ? h_dev / std::max(h_scale, 1e-300) : h_dev / (1.0 + h_scale)};
      // An autonomous model's Hamiltonian is constant, 0 at τ (a check of the costates themselves).
      if (!time_varying && r.hamiltonian.front() > 1e-6)
        r.failures.push_back("the Hamiltonian " + std::string(abnormal ? "psi'f" : "1 + psi'f") +
                             " is not 0 along the trajectory (" + std::to_string(r.hamiltonian.front()) + ")");
      for (int j = 0; j < m; ++j) {
        const std::string& name = model.info().controls[j].name;
        if (d.upper[j] == d.lower[j]) continue;  // a control held fixed has no bound to choose
        if (!(sigma_max[j] > 1e-9 * sigma_scale[j])) {
          r.singular[j] = 1;
          r.failures.push_back("the switching function of control " + name + " vanishes on the whole horizon (a singular arc)");
          continue;
        }
        int agree = 0, counted = 0;
        for (int s = 0; s < S; ++s) {
          if (near_switch(samples.t[s])) continue;
          // σ_j < 0 picks the upper bound, σ_j > 0 the lower (eqs. 3.2-3.3).
          const double wrong = std::max(-required_sign(s, j) * r.sigma[static_cast<std::size_t>(s) * m + j], 0.0);
          ++counted;
          if (wrong <= 1e-7 * sigma_max[j]) ++agree;
          r.worst[j] = std::max(r.worst[j], wrong / sigma_max[j]);
        }
        r.agreement[j] = counted > 0 ? static_cast<double>(agree) / counted : 1.0;
        for (int s = 0; s < S; ++s)
          for (int k = 0; k < c.num_switches(); ++k)
            if (c.switch_control[k] == j && samples.t[s] == c.switch_times[k])
              r.at_switches[j] = std::max(r.at_switches[j], std::abs(r.sigma[static_cast<std::size_t>(s) * m + j]) / sigma_max[j]);
        if (r.worst[j] > 1e-6) {
          std::ostringstream why;
          why << "control " << name << " is on the bound its switching function rejects (eqs. 3.2-3.3) on "
              << std::round(1000.0 * (1.0 - r.agreement[j])) / 10.0 << "% of the horizon (worst |sigma| " << r.worst[j]
              << " of its largest)";
          r.failures.push_back(why.str());
        }
        if (r.at_switches[j] > 1e-6) {
          std::ostringstream why;
          why << "the switching function of control " << name << " does not vanish at its switches ("
              << r.at_switches[j] << " of its largest)";
          r.failures.push_back(why.str());
        }
      }
      return r;
    };
    Check chosen;
    bool chosen_abnormal = false;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      Check r = check(candidates[k].first, candidates[k].second);
      const bool better = k == 0 || (r.failures.empty() && !chosen.failures.empty());
      if (better) {
        chosen = std::move(r);
        chosen_abnormal = candidates[k].second;
      }
      if (chosen.failures.empty()) break;
    }
    cert.abnormal = chosen_abnormal;
    cert.t = samples.t;
    cert.sigma = chosen.sigma;
    cert.sign_agreement = chosen.agreement;
    cert.worst_sign_violation = chosen.worst;
    cert.switching_function_at_switches = chosen.at_switches;
    cert.singular = chosen.singular;
    cert.hamiltonian_deviation = chosen.hamiltonian.front();
    failures.insert(failures.end(), chosen.failures.begin(), chosen.failures.end());
  }

  // 4. A shorter τ with the same structure: the nearest it gets to the target.
  cert.shorter_tau = tau * (1.0 - 1e-3);
  std::vector<Sequence> shorter = seq;  // the same structure, every switch scaled with τ
  for (auto& s : shorter)
    for (double& t : s.times) t *= 1.0 - 1e-3;
  double tau_short = cert.shorter_tau;
  const NewtonOutcome near = gauss_newton(problem, shorter, tau_short, true, 12, 0.0);
  cert.shorter_tau_distance = near.last.status.ok ? near.last.norm : PolishCertificate::kNaN;
  if (!near.last.status.ok) {
    failures.push_back("the same structure could not be integrated at tau = " + std::to_string(cert.shorter_tau) +
                       " (" + near.last.status.message + "): no check for a shorter time");
  } else if (!(cert.shorter_tau_distance > 1e3 * std::max(cert.independent_distance, 1e-14 * scale))) {
    std::ostringstream why;
    why << "at tau = " << cert.shorter_tau << " the same structure gets within " << cert.shorter_tau_distance
        << " of the target: a shorter time may exist";
    failures.push_back(why.str());
  }

  cert.certified = failures.empty();
  if (cert.certified) {
    std::ostringstream v;
    v << "certified" << (cert.abnormal ? " (an abnormal extremal: the target is reached tangentially)" : "")
      << ": CVODES ends " << cert.independent_distance << " from the target; the switching functions "
      << "have the minimum principle's signs on every arc and vanish at the switches; ";
    if (std::isfinite(cert.reduced_hessian_min))
      v << "tau is strictly least on the structure's " << cert.unknowns - cert.rank
        << "-dimensional set of solutions (reduced Hessian " << cert.reduced_hessian_min << ")";
    else
      v << "the solution is isolated (condition " << cert.condition << ")";
    cert.verdict = v.str();
  } else {
    std::string v = "not certified: ";
    for (std::size_t k = 0; k < failures.size(); ++k) v += (k > 0 ? "; " : "") + failures[k];
    cert.verdict = v;
  }
}

}  // namespace

BangBangGuess bang_bang_structure(const std::vector<double>& u, int intervals, double tau,
                                  const std::vector<double>& lower, const std::vector<double>& upper,
                                  const ModelInfo& info) {
  const int m = info.num_controls();
  ATTAIN_ASSERT(static_cast<int>(u.size()) == intervals * m, "bang_bang_structure: u has the wrong size");
  BangBangGuess g;
  const std::vector<ControlArcs> arcs = switching_structure(u, intervals, lower, upper, tau);
  std::vector<Sequence> seq(m);
  for (int j = 0; j < m; ++j) {
    const ControlArcs& a = arcs[j];
    const std::size_t interior = a.arcs.find('0');
    if (interior != std::string::npos) {
      std::ostringstream why;
      why << "control " << info.controls[j].name << " is between its bounds from t = "
          << (interior == 0 ? 0.0 : a.switches[interior - 1]) << " to "
          << (interior + 1 == a.arcs.size() ? tau : a.switches[interior]) << " (arcs " << a.arcs
          << "): an interior or singular arc, which a bang-bang polish cannot represent";
      g.reason = why.str();
      return g;
    }
    for (char side : a.arcs) seq[j].values.push_back(side == '+' ? upper[j] : lower[j]);
    seq[j].times = a.switches;
  }
  g.control = merge(seq, tau, nullptr);
  g.ok = true;
  return g;
}

PolishResult polish_structure(const TerminalProblemData& problem_data, const BangBangControl& guess,
                              const PolishOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  // Checked, with the model's defaults filled in (parameters, weights, bounds).
  const TerminalProblemData d = TerminalProblem::validated(problem_data);
  PolishResult result;
  result.grid_tau = guess.tau;
  ArcIntegrationOptions arc;
  arc.rtol = options.rtol;
  arc.atol = options.atol;
  const SwitchingTimeProblem problem(d.model.dynamics(), d.parameters, d.x0, d.target, d.weights, arc);
  std::vector<Sequence> seq = split(guess);
  double tau = guess.tau;
  const double tolerance = 1e-12 * norm_scale(d);
  NewtonOutcome newton;
  int total = 0;
  // Every way out of this loop leaves `newton` describing `seq` as it is.
  for (int attempt = 0;; ++attempt) {
    newton = gauss_newton(problem, seq, tau, false, options.max_iterations, tolerance);
    total += newton.iterations;
    const bool may_simplify = attempt < 5;
    // Arcs that shrank to nothing: a simpler structure; solve again without them.
    if (may_simplify && drop_vanished_arcs(seq, tau, 1e-7 * tau)) continue;
    // Solved, but on a nearly singular Jacobian with as many equations as unknowns
    // or more: an arc that is only just there (a switch where the switching function
    // touches zero, as in a tangential approach) leaves r quadratic in its length, so
    // its length and τ are known only to the square root of the tolerance. Without
    // that arc the structure is regular; if it still reaches the target, it is the
    // answer.
    if (!may_simplify || !newton.ok || newton.last.jac.cols() > newton.last.jac.rows()) break;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(newton.last.jac);
    const Eigen::VectorXd sv = svd.singularValues();
    if (sv.size() == 0 || sv[sv.size() - 1] > 1e-6 * sv[0]) break;
    std::vector<Sequence> simpler = seq;
    double tau_simpler = tau;
    if (!drop_shortest_arc(simpler, tau_simpler)) break;
    const NewtonOutcome again = gauss_newton(problem, simpler, tau_simpler, false, options.max_iterations, tolerance);
    total += again.iterations;
    if (!again.ok) break;
    seq = std::move(simpler);
    tau = tau_simpler;
    newton = again;
  }
  // More unknowns than equations: a manifold of solutions; the least τ on it.
  if (newton.ok && newton.last.jac.cols() > newton.last.jac.rows()) {
    Eigen::VectorXd mu;
    newton = kkt_newton(problem, seq, tau, options.max_iterations, tolerance, mu);
    total += newton.iterations;
  }
  result.iterations = total;
  if (!newton.ok) {
    result.status = "failed: " + newton.why;
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }
  std::vector<double> x_final;
  const Evaluation final_eval = evaluate(problem, seq, tau, true, &x_final);
  result.polished = final_eval.status.ok && final_eval.norm <= 1e3 * tolerance;
  if (!result.polished) {
    result.status = "failed: " + (final_eval.status.ok ? "the polished control ends " + std::to_string(final_eval.norm) +
                                                             " from the target"
                                                       : final_eval.status.message);
  } else {
    result.status = "polished";
    result.tau = tau;
    result.control = merge(seq, tau, nullptr);
    result.residual = final_eval.norm;
    certify(d, problem, seq, tau, final_eval, x_final, options, result.certificate);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PolishResult polish_minimum_time(const TimeSweepConfig& config, const SweepOutcome& outcome,
                                 const PolishOptions& options) {
  PolishResult skipped;
  skipped.grid_tau = outcome.tau_star;
  if (!outcome.reached) {
    skipped.status = "skipped: the target was not reached (no minimum time to polish)";
    return skipped;
  }
  const ModelInfo& info = config.problem.model->info();
  const TerminalProblemData d = TerminalProblem::validated(config.problem);
  const std::vector<double>& lower = d.lower;
  const std::vector<double>& upper = d.upper;
  std::string reasons;
  PolishResult failed;
  // Below τ* first: there the terminal problem's optimum is strictly bang-bang.
  for (int task : {outcome.bracket_lo_task, outcome.optimal_task}) {
    if (task < 0 || task >= static_cast<int>(outcome.tasks.size()) || outcome.tasks[task].status.failed()) continue;
    const TauResult& r = outcome.tasks[task];
    const BangBangGuess guess = bang_bang_structure(r.u, r.intervals, r.tau, lower, upper, info);
    if (!guess.ok) {
      reasons += (reasons.empty() ? "" : "; ") + ("at tau = " + std::to_string(r.tau) + ": " + guess.reason);
      continue;
    }
    PolishResult p = polish_structure(d, guess.control, options);
    p.grid_tau = outcome.tau_star;
    p.from_task = task;
    if (p.polished && p.certificate.certified) return p;
    // Kept if nothing better comes: a polished answer before a failed one.
    if (failed.status.empty() || (p.polished && !failed.polished)) failed = p;
  }
  if (!failed.status.empty()) return failed;
  skipped.status = "skipped: " + (reasons.empty() ? std::string("no solved task to take the structure from") : reasons);
  return skipped;
}

}  // namespace attain
