// After a multi-start identification: which starts found the same optimum, and
// what the data determine at the best one.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace attain {

// The optimum index of each start: 0 = the best (lowest-cost) optimum, 1 = the
// next, …; -1 for a failed start (cost NaN or ±inf; its estimate is not read).
//
// Starts are taken in order of cost (ties: the lower start index first). A start
// joins the first existing optimum whose best cost c_opt matches its cost c,
//   |c − c_opt| <= cost_tolerance · max(|c_opt|, cost_floor),
// and whose best start lies within distance_tolerance of it (Euclidean, in the
// scaled parameter space of `scaled_estimates`); otherwise it opens a new optimum.
//
// With non-identifiable parameters the starts that reach the best cost may lie
// anywhere on a set of equally good parameters, far apart. With merge_equal_cost
// (the default) every start whose cost matches the best optimum's is put in
// optimum 0 whatever its distance, because "several parameter sets fit equally
// well" is exactly what the user should see; the spread of optimum 0 then shows
// how far apart they are. Worse optima always use both cost and distance.
//
// InputError: sizes differ (costs vs estimates, or estimates of successful starts
// among themselves), a tolerance or the floor is negative or NaN.
std::vector<int> group_optima(const std::vector<double>& costs,
                              const std::vector<std::vector<double>>& scaled_estimates, double cost_tolerance,
                              double cost_floor, double distance_tolerance, bool merge_equal_cost = true);

struct IdentifiabilityReport {
  std::vector<double> singular_values;  // of S (residuals × parameters), descending; min(rows, p) of them
  int rank = 0;                         // number of singular values > rank_tolerance · s_max
  Eigen::MatrixXd
      identifiable;  // p × rank: right singular vectors of the nonzero singular values (directions the data determine)
  Eigen::MatrixXd null_space;  // p × (p − rank): orthonormal, the non-identifiable directions
  std::vector<double> spread;  // per parameter: max − min over the given estimates (empty when none are given)
  std::vector<double> relative_spread;  // spread / max(|median|, tiny) (empty when none are given)
  // Parameters the rank calls determined (alone) whose relative spread across the
  // best optimum's starts still exceeds kWeakSpread: determined in principle, not in practice.
  std::vector<std::string> weakly_determined;
  static constexpr double kWeakSpread = 0.01;
  std::string summary;  // plain words, several lines
};

// S: sensitivities of the residuals to the parameters at the best estimate
// (rows × p, any scaling the caller chooses; the directions are in that scaling).
// names: p parameter names. best_optimum_estimates: the estimates of the starts
// in optimum 0 (each of length p; may be empty).
//
// The summary describes the null space by a basis in reduced row-echelon form
// (Gauss–Jordan with complete pivoting), which spans the same space as
// null_space but involves as few parameters per direction as it can, so
// "M_z and M_c move together" reads as such instead of as an arbitrary rotation.
//
// InputError: names.size() != S.cols(), S has no columns or a non-finite entry,
// an estimate's length is not p, rank_tolerance is negative or NaN.
IdentifiabilityReport analyse_identifiability(const Eigen::MatrixXd& S, const std::vector<std::string>& names,
                                              const std::vector<std::vector<double>>& best_optimum_estimates,
                                              double rank_tolerance = 1e-8);

}  // namespace attain
