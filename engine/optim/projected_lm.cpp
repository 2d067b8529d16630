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
  std::vector<char> free_var(V);
  OptimizerSummary summary;

  double J = f.residual_jacobian(x.data(), r.data(), St.data());
  ++summary.gradient_evaluations;
  if (!std::isfinite(J)) {
    summary.reason = StopReason::kNumericalFailure;
    summary.message = "the cost is not finite at the starting point";
    summary.cost = J;
    return summary;
  }
  double mu = -1.0, nu = 2.0;
  for (;;) {
    if (stop_at_floor_or_limit(J, options, summary)) break;
    // Free variables: those not pressed against a bound by the gradient g = Sᵀ r.
    const VectorXd g = St * r;
    double pg = 0.0;
    std::vector<int> F;
    for (int k = 0; k < V; ++k) {
      const bool held = (x[k] <= lower[k] && g[k] > 0.0) || (x[k] >= upper[k] && g[k] < 0.0);
      free_var[k] = !held;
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
    const int nf = static_cast<int>(F.size());
    MatrixXd StF(nf, n);
    for (int i = 0; i < nf; ++i) StF.row(i) = St.row(F[i]);
    const bool variable_space = nf <= n;
    const MatrixXd A = variable_space ? MatrixXd(StF * StF.transpose()) : MatrixXd(StF.transpose() * StF);
    const double scale = std::max(A.diagonal().maxCoeff(), std::numeric_limits<double>::min());
    if (mu < 0.0) mu = 1e-3 * scale;
    mu = std::max(mu, 1e-14 * scale);  // keeps A + μI well conditioned when S_F is rank-deficient
    const Eigen::LLT<MatrixXd> llt(A + mu * MatrixXd::Identity(A.rows(), A.cols()));
    const VectorXd step = variable_space ? VectorXd(-llt.solve(StF * r)) : VectorXd(-StF * llt.solve(r));
    // The clipped step d, and the model's prediction of the decrease it brings.
    trial = x;
    VectorXd Sd = VectorXd::Zero(n);
    for (int i = 0; i < nf; ++i) {
      const int k = F[i];
      trial[k] = std::clamp(x[k] + step[i], lower[k], upper[k]);
      Sd.noalias() += (trial[k] - x[k]) * St.row(k).transpose();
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
      x = trial;
      const double J_previous = J;
      J = f.residual_jacobian(x.data(), r.data(), St.data());
      ++summary.gradient_evaluations;
      ++summary.iterations;
      mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (std::abs(J_previous - J) <= options.cost_change_tolerance * std::max(std::abs(J), 1.0) &&
          J > options.cost_floor) {
        summary.reason = StopReason::kCostChange;
        break;
      }
    } else {
      mu *= nu;
      nu *= 2.0;
      if (mu > 1e16 * scale) {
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
  return summary;
}

}  // namespace attain
