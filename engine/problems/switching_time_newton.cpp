#include "engine/problems/switching_time_newton.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.hpp"

namespace attain::switching_time {

namespace {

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

}  // namespace

BangBangControl merge(const std::vector<Sequence>& seq, double tau, std::vector<int>* order) {
  struct Event {
    double t;
    int control, unknown, index;
  };
  std::vector<Event> events;
  int unknown = 0;
  for (int j = 0; j < static_cast<int>(seq.size()); ++j)
    for (int k = 0; k < static_cast<int>(seq[j].times.size()); ++k)
      events.push_back({seq[j].times[k], j, unknown++, k});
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

Evaluation evaluate(const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq, double tau,
                    bool with_jacobian, std::vector<double>* x_final) {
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

// Gauss–Newton on r(z) = 0 (minimum-norm steps when there are more unknowns than
// equations), damped to keep each control's switches ordered, with backtracking
// on ‖r‖. τ may be held fixed (the shorter-τ check).
NewtonOutcome gauss_newton(const SwitchingTimeProblem& problem, std::vector<Sequence>& seq, double& tau, bool fix_tau,
                           int max_iterations, double tolerance) {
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
    why << "the switching-time equations stop at a distance " << e.norm << " from the target after " << out.iterations
        << " Gauss-Newton iterations";
    out.why = why.str();
  }
  out.last = std::move(e);
  return out;
}

// ∇²_z (μᵀ r) by central differences of the exact Jᵀμ (2(K + 1) more integrations).
// The step, 1e-5 τ or less, balances the integration's noise (~1e-12 / h) against
// the differences' own error (~h²).
bool lagrangian_hessian(const SwitchingTimeProblem& problem, const std::vector<Sequence>& seq, double tau,
                        const Eigen::VectorXd& mu, Eigen::MatrixXd& H) {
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
    if (!lagrangian_hessian(problem, seq, tau, mu, H)) break;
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
           "solution set was not found (distance "
        << e.norm << ", stationarity " << (e_tau + e.jac.transpose() * mu).norm() << " after " << out.iterations
        << " iterations)";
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

void SolveOptions::validate() const {
  if (max_iterations < 1) throw InputError("polish.max_iterations", "must be at least 1");
  if (!(tolerance > 0.0 && tolerance < 1e-3)) throw InputError("polish.tolerance", "must be in (0, 1e-3)");
  if (simplifications < 0) throw InputError("polish.simplifications", "must be at least 0");
  if (!(vanished_arc > 0.0 && vanished_arc < 1e-2)) throw InputError("polish.vanished_arc", "must be in (0, 1e-2)");
  if (!(near_singular > 0.0 && near_singular < 1.0)) throw InputError("polish.near_singular", "must be in (0, 1)");
}

Solution solve(const SwitchingTimeProblem& problem, const TerminalProblemData& d, const BangBangControl& guess,
               const SolveOptions& options) {
  std::vector<Sequence> seq = split(guess);
  double tau = guess.tau;
  const double tolerance = options.tolerance * norm_scale(d);
  NewtonOutcome newton;
  int total = 0;
  // Every way out of this loop leaves `newton` describing `seq` as it is.
  for (int attempt = 0;; ++attempt) {
    newton = gauss_newton(problem, seq, tau, false, options.max_iterations, tolerance);
    total += newton.iterations;
    const bool may_simplify = attempt < options.simplifications;
    // Arcs that shrank to nothing: a simpler structure; solve again without them.
    if (may_simplify && drop_vanished_arcs(seq, tau, options.vanished_arc * tau)) continue;
    // Solved, but on a nearly singular Jacobian with as many equations as unknowns
    // or more: an arc that is only just there (a switch where the switching function
    // touches zero, as in a tangential approach) leaves r quadratic in its length, so
    // its length and τ are known only to the square root of the tolerance. Without
    // that arc the structure is regular; if it still reaches the target, it is the
    // answer.
    if (!may_simplify || !newton.ok || newton.last.jac.cols() > newton.last.jac.rows()) break;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(newton.last.jac);
    const Eigen::VectorXd sv = svd.singularValues();
    if (sv.size() == 0 || sv[sv.size() - 1] > options.near_singular * sv[0]) break;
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
  Solution s;
  s.newton = std::move(newton);
  s.seq = std::move(seq);
  s.tau = tau;
  s.iterations = total;
  s.tolerance = tolerance;
  return s;
}

}  // namespace attain::switching_time
