#include "engine/problems/minimum_time_certificate.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/integrators/cvodes_sensitivity.hpp"

namespace attain {

using switching_time::Evaluation;
using switching_time::gauss_newton;
using switching_time::lagrangian_hessian;
using switching_time::merge;
using switching_time::NewtonOutcome;
using switching_time::norm_scale;
using switching_time::Sequence;

void CertificateOptions::validate() const {
  auto in = [](double v, double lo, double hi, const char* field) {
    if (!(v > lo && v < hi))
      throw InputError(field,
                       "must be in (" + std::to_string(lo) + ", " + std::to_string(hi) + "), got " + std::to_string(v));
  };
  in(rtol, 0.0, 1e-3, "polish.certificate.rtol");
  if (max_steps < 1) throw InputError("polish.certificate.max_steps", "must be at least 1");
  in(distance, 0.0, 1.0, "polish.certificate.distance");
  in(rank, 0.0, 1.0, "polish.certificate.rank");
  in(multiplier, 0.0, 1.0, "polish.certificate.multiplier");
  in(reduced_hessian, 0.0, 1.0, "polish.certificate.reduced_hessian");
  if (samples < 2) throw InputError("polish.certificate.samples", "must be at least 2");
  in(switch_window, 0.0, 1e-2, "polish.certificate.switch_window");
  in(sign, 0.0, 1.0, "polish.certificate.sign");
  in(violation, 0.0, 1.0, "polish.certificate.violation");
  in(at_switch, 0.0, 1.0, "polish.certificate.at_switch");
  in(hamiltonian, 0.0, 1.0, "polish.certificate.hamiltonian");
  in(singular, 0.0, 1.0, "polish.certificate.singular");
  in(shorter, 0.0, 0.5, "polish.certificate.shorter");
  if (shorter_iterations < 1) throw InputError("polish.certificate.shorter_iterations", "must be at least 1");
  if (!(shorter_margin >= 1.0)) throw InputError("polish.certificate.shorter_margin", "must be at least 1");
}

void certify_minimum_time(const TerminalProblemData& d, const SwitchingTimeProblem& problem,
                          const std::vector<Sequence>& seq, double tau, const Evaluation& e,
                          const std::vector<double>& x_polish, const CertificateOptions& options,
                          MinimumTimeCertificate& cert) {
  const Model& model = *d.model;
  const int n = model.num_states(), m = model.num_controls();
  const BangBangControl c = merge(seq, tau, nullptr);
  const double scale = norm_scale(d);
  std::vector<std::string> failures;

  // 1. An independent integration: CVODES, restarted at every switch.
  CvodesOptions cv;
  cv.rtol = options.rtol;
  cv.atol = options.rtol * 1e-2;
  cv.max_steps = options.max_steps;
  // Adams for a non-stiff model (at 1e-12 BDF's order 5 leaves errors near 1e-10).
  cv.bdf = model.info().stiffness == Stiffness::kStiff;
  cv.newton = cv.bdf;
  {
    std::ostringstream name;
    name << "CVODES " << (cv.bdf ? "BDF" : "Adams") << ", rtol " << cv.rtol << ", atol " << cv.atol
         << ", restarted at every switch";
    cert.integrator = name.str();
  }
  std::vector<double> x_cv(n);
  try {
    CvodesSensitivityIntegrator integrator(d.model.dynamics(), {}, cv);
    const IntegrationStatus s =
        integrator.integrate(d.parameters.data(), d.x0.data(), c.as_input(), {tau}, x_cv.data(), nullptr);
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
  if (!(cert.independent_distance <= options.distance * scale)) {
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
    if (sv[k] > options.rank * smax) ++cert.rank;
  cert.condition = sv.size() > 0 && sv[sv.size() - 1] > 0.0 ? smax / sv[sv.size() - 1] : INFINITY;

  // 3. The multiplier μ (Jᵀμ = −e_τ) and the costates it gives.
  const int rows = problem.num_residuals(), K = static_cast<int>(e.jac.cols()) - 1;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(K + 1);
  rhs[K] = -1.0;
  const Eigen::VectorXd mu_least = e.jac.transpose().completeOrthogonalDecomposition().solve(rhs);
  cert.multiplier_residual = (e.jac.transpose() * mu_least - rhs).norm();
  if (!(cert.multiplier_residual <= options.multiplier))
    failures.push_back("no multiplier makes the switches stationary (residual " +
                       std::to_string(cert.multiplier_residual) + ")");

  // Isolated: with as many equations as unknowns, full rank; with more unknowns (a
  // manifold of solutions), full row rank and τ strictly least on the manifold: the
  // Lagrangian's Hessian positive definite on J's null space.
  if (cert.unknowns <= rows) {
    cert.isolated = cert.rank == cert.unknowns;
  } else if (cert.rank == rows) {
    Eigen::MatrixXd H;
    if (lagrangian_hessian(problem, seq, tau, mu_least, H)) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> full(e.jac, Eigen::ComputeFullV);
      const Eigen::MatrixXd Z = full.matrixV().rightCols(cert.unknowns - rows);
      const Eigen::MatrixXd reduced = Z.transpose() * H * Z;
      cert.reduced_hessian_min = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(reduced).eigenvalues().minCoeff();
      cert.isolated = cert.reduced_hessian_min > options.reduced_hessian * H.norm();
    }
  }
  if (!cert.isolated) {
    std::ostringstream why;
    why << "the switching-time equations have rank " << cert.rank << " for " << cert.unknowns << " unknowns";
    if (cert.unknowns > rows && std::isfinite(cert.reduced_hessian_min))
      why << " and tau is not strictly least on their solution set (reduced Hessian " << cert.reduced_hessian_min
          << ")";
    why << ": the solution is not isolated";
    failures.push_back(why.str());
  }

  const int samples_count = options.samples;
  std::vector<double> times;
  for (int i = 0; i < samples_count; ++i) times.push_back(tau * i / samples_count);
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
    failures.push_back("the costates could not be integrated: " +
                       (ts.ok ? std::string("samples missing") : ts.message));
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
        if (std::abs(t - sw) <= options.switch_window * tau) return true;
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
          if (h > 0.0)
            lo = std::max(lo, (-tol - g) / h);
          else if (h < 0.0)
            hi = std::min(hi, (-tol - g) / h);
          else if (g < -tol)
            lo = INFINITY;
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
      if (!time_varying && r.hamiltonian.front() > options.hamiltonian)
        r.failures.push_back("the Hamiltonian " + std::string(abnormal ? "psi'f" : "1 + psi'f") +
                             " is not 0 along the trajectory (" + std::to_string(r.hamiltonian.front()) + ")");
      for (int j = 0; j < m; ++j) {
        const std::string& name = model.info().controls[j].name;
        if (d.upper[j] == d.lower[j]) continue;  // a control held fixed has no bound to choose
        if (!(sigma_max[j] > options.singular * sigma_scale[j])) {
          r.singular[j] = 1;
          r.failures.push_back("the switching function of control " + name +
                               " vanishes on the whole horizon (a singular arc)");
          continue;
        }
        int agree = 0, counted = 0;
        for (int s = 0; s < S; ++s) {
          if (near_switch(samples.t[s])) continue;
          // σ_j < 0 picks the upper bound, σ_j > 0 the lower (eqs. 3.2-3.3).
          const double wrong = std::max(-required_sign(s, j) * r.sigma[static_cast<std::size_t>(s) * m + j], 0.0);
          ++counted;
          if (wrong <= options.sign * sigma_max[j]) ++agree;
          r.worst[j] = std::max(r.worst[j], wrong / sigma_max[j]);
        }
        r.agreement[j] = counted > 0 ? static_cast<double>(agree) / counted : 1.0;
        for (int s = 0; s < S; ++s)
          for (int k = 0; k < c.num_switches(); ++k)
            if (c.switch_control[k] == j && samples.t[s] == c.switch_times[k])
              r.at_switches[j] =
                  std::max(r.at_switches[j], std::abs(r.sigma[static_cast<std::size_t>(s) * m + j]) / sigma_max[j]);
        if (r.worst[j] > options.violation) {
          std::ostringstream why;
          why << "control " << name << " is on the bound its switching function rejects (eqs. 3.2-3.3) on "
              << std::round(1000.0 * (1.0 - r.agreement[j])) / 10.0 << "% of the horizon (worst |sigma| " << r.worst[j]
              << " of its largest)";
          r.failures.push_back(why.str());
        }
        if (r.at_switches[j] > options.at_switch) {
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
  cert.shorter_tau = tau * (1.0 - options.shorter);
  std::vector<Sequence> shorter = seq;  // the same structure, every switch scaled with τ
  for (auto& s : shorter)
    for (double& t : s.times) t *= 1.0 - options.shorter;
  double tau_short = cert.shorter_tau;
  const NewtonOutcome near = gauss_newton(problem, shorter, tau_short, true, options.shorter_iterations, 0.0);
  cert.shorter_tau_distance = near.last.status.ok ? near.last.norm : MinimumTimeCertificate::kNaN;
  if (!near.last.status.ok) {
    failures.push_back("the same structure could not be integrated at tau = " + std::to_string(cert.shorter_tau) +
                       " (" + near.last.status.message + "): no check for a shorter time");
  } else if (!(cert.shorter_tau_distance >
               options.shorter_margin * std::max(cert.independent_distance, 1e-14 * scale))) {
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

}  // namespace attain
