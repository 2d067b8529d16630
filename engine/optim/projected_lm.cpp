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
    MatrixXd A = MatrixXd::Zero(n, n);
    for (int k = 0; k < V; ++k) {
      const bool held = (x[k] <= lower[k] && g[k] > 0.0) || (x[k] >= upper[k] && g[k] < 0.0);
      free_var[k] = !held;
      if (held) continue;
      pg = std::max(pg, std::abs(g[k]));
      A.noalias() += St.row(k).transpose() * St.row(k);
    }
    if (pg <= options.projected_gradient_tolerance) {
      summary.reason = StopReason::kProjectedGradient;
      break;
    }
    const double scale = std::max(A.diagonal().maxCoeff(), std::numeric_limits<double>::min());
    if (mu < 0.0) mu = 1e-3 * scale;
    mu = std::max(mu, 1e-14 * scale);  // keeps A + μI well conditioned when rank(S_F) < n

    Eigen::LLT<MatrixXd> llt(A + mu * MatrixXd::Identity(n, n));
    const VectorXd y = llt.solve(r);
    // The clipped step d, and the model's prediction of the decrease it brings.
    VectorXd Sd = VectorXd::Zero(n);
    for (int k = 0; k < V; ++k) {
      const double step = free_var[k] ? -St.row(k).dot(y) : 0.0;
      trial[k] = std::clamp(x[k] + step, lower[k], upper[k]);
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
