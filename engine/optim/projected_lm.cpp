#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/optim/optimizer.hpp"

namespace attain {

OptimizerSummary minimize_projected_lm(BoxLeastSquares& f, const std::vector<double>& lower,
                                       const std::vector<double>& upper, std::vector<double>& x,
                                       const OptimizerOptions& options) {
  using Eigen::MatrixXd;
  using Eigen::VectorXd;
  const int n = f.num_residuals();
  const int V = static_cast<int>(x.size());
  for (int k = 0; k < V; ++k) x[k] = std::clamp(x[k], lower[k], upper[k]);
  // S is row-major n × V: as an Eigen column-major matrix it is V × n, i.e. Sᵀ.
  MatrixXd St(V, n);
  VectorXd r(n), r_trial(n);
  std::vector<double> trial(V);
  OptimizerSummary summary;

  double J = f.residual_jacobian(x.data(), r.data(), St.data());
  ++summary.gradient_evaluations;
  if (!std::isfinite(J)) {
    summary.reason = StopReason::kNumericalFailure;
    summary.message = "the cost is not finite at the starting point";
    summary.cost = J;
    return summary;
  }
  IterationTracer tracer(options, static_cast<std::size_t>(V));
  auto trace_iterate = [&] {
    if (!tracer.on()) return;
    const VectorXd g = St * r;
    tracer.record(summary, J, projected_gradient_norm(x.data(), g.data(), lower, upper), x.data());
  };
  trace_iterate();
  double mu = -1.0, nu = 2.0;
  long rejected_in_a_row = 0;
  for (;;) {
    if (stop_at_floor_or_limit(J, options, summary)) break;
    // Each rejection at least doubles μ, so a few dozen in a row mean μ no longer
    // grows (μ, or the scale it is measured against, is not finite).
    if (rejected_in_a_row > 200) {
      summary.reason = StopReason::kNumericalFailure;
      summary.message = "the damping stopped growing without a step being accepted (non-finite numbers)";
      break;
    }
    // Free variables: those not pressed against a bound by the gradient g = Sᵀ r.
    const VectorXd g = St * r;
    double pg = 0.0;
    std::vector<int> F;
    for (int k = 0; k < V; ++k) {
      const bool held = (x[k] <= lower[k] && g[k] > 0.0) || (x[k] >= upper[k] && g[k] < 0.0);
      if (held) continue;
      F.push_back(k);
      pg = std::max(pg, std::abs(g[k]));
    }
    if (pg <= options.projected_gradient_tolerance) {
      summary.reason = StopReason::kProjectedGradient;
      break;
    }
    // The damped step on the free variables, −(S_FᵀS_F + μI)⁻¹ S_Fᵀ r, solved in
    // whichever space is smaller: variables (identification: many residuals) or
    // residuals (terminal problems: n residuals, N·m controls), −S_Fᵀ(S_F S_Fᵀ + μI)⁻¹ r.
    // A variable the step would push past its bound is put on the bound, leaves F,
    // and the step is solved again for the rest from r + S d (its move included).
    // Merely clipping the step instead leaves the rest of it aimed at a point that
    // is no longer reachable: measured on the robot's identification, it made the
    // trial fail again and again near a bound and tripled the iterations.
    double scale = 0.0;
    trial = x;
    VectorXd Sd = VectorXd::Zero(n);
    for (int pass = 0; !F.empty(); ++pass) {
      const int nf = static_cast<int>(F.size());
      MatrixXd StF(nf, n);
      for (int i = 0; i < nf; ++i) StF.row(i) = St.row(F[i]);
      const VectorXd rd = r + Sd;
      const bool variable_space = nf <= n;
      const MatrixXd A = variable_space ? MatrixXd(StF * StF.transpose()) : MatrixXd(StF.transpose() * StF);
      if (pass == 0) {
        scale = std::max(A.diagonal().maxCoeff(), std::numeric_limits<double>::min());
        if (!std::isfinite(scale)) break;  // reported below: S overflows
        if (mu < 0.0) mu = 1e-3 * scale;
        mu = std::max(mu, 1e-14 * scale);  // keeps A + μI well conditioned when S_F is rank-deficient
      }
      const Eigen::LLT<MatrixXd> llt(A + mu * MatrixXd::Identity(A.rows(), A.cols()));
      const VectorXd step = variable_space ? VectorXd(-llt.solve(StF * rd)) : VectorXd(-StF * llt.solve(rd));
      std::vector<int> still_free;
      std::vector<char> clipped(nf, 0);
      bool crossed = false;
      for (int i = 0; i < nf; ++i) {
        const int k = F[i];
        const double to = x[k] + step[i];
        if (to < lower[k] || to > upper[k]) {
          crossed = true;
          clipped[i] = 1;
          trial[k] = std::clamp(to, lower[k], upper[k]);
          Sd.noalias() += (trial[k] - x[k]) * St.row(k).transpose();
        } else {
          still_free.push_back(k);
        }
      }
      // The last pass, or no bound crossed: the free variables take their step.
      if (!crossed || pass + 1 >= 8 || still_free.empty()) {
        for (int i = 0; i < nf; ++i) {
          const int k = F[i];
          if (clipped[i]) continue;
          trial[k] = x[k] + step[i];
          Sd.noalias() += step[i] * St.row(k).transpose();
        }
        break;
      }
      F = std::move(still_free);
    }
    // A Jacobian beyond a double's range (a state near overflow: τ = 1e60 in a
    // double integrator) gives no usable step; damping it further never ends.
    if (!std::isfinite(scale)) {
      summary.reason = StopReason::kNumericalFailure;
      summary.message = "the Jacobian is not finite (the states are beyond a double's range)";
      break;
    }
    // J − ½‖r + S d‖², written without the cancellation of the difference.
    const double predicted = -(r.dot(Sd) + 0.5 * Sd.squaredNorm());
    double rho = -1.0, J_trial = std::numeric_limits<double>::infinity();
    if (predicted > 0.0) {
      J_trial = f.cost(trial.data());
      ++summary.cost_evaluations;
      if (std::isfinite(J_trial)) rho = (J - J_trial) / predicted;
    }
    if (rho > 1e-4) {
      rejected_in_a_row = 0;
      x = trial;
      const double J_previous = J;
      J = f.residual_jacobian(x.data(), r.data(), St.data());
      ++summary.gradient_evaluations;
      ++summary.iterations;
      trace_iterate();
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (std::abs(J_previous - J) <= options.cost_change_tolerance * std::max(std::abs(J), 1.0) &&
          J > options.cost_floor) {
        summary.reason = StopReason::kCostChange;
        break;
      }
    } else {
      ++rejected_in_a_row;
      mu *= nu;
      nu *= 2.0;
      if (!(mu <= 1e16 * scale)) {  // NaN too: never damped into an endless loop
        // Damped to a projected-gradient step, and still no decrease. When even the
        // model promises nothing beyond rounding, J is converged; otherwise the step failed.
        if (predicted <= 1e-12 * J) {
          summary.reason = StopReason::kCostChange;
          summary.message = "no decrease beyond rounding is left";
        } else {
          summary.reason = StopReason::kLineSearchFailure;
          summary.message = "no damped Gauss-Newton step lowers J";
        }
        break;
      }
    }
  }
  summary.cost = J;
  tracer.finish(summary);
  return summary;
}

}  // namespace attain
