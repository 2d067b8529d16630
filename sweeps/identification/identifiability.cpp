// Grouping multi-start results into optima, and the SVD of the sensitivity
// matrix at the best one, told in plain words.
#include "sweeps/identification/identifiability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

#include "engine/errors.hpp"

namespace attain {
namespace {

void require_non_negative(double value, const char* what) {
  if (!(value >= 0.0))  // also rejects NaN
    throw InputError(std::string(what) + " must be non-negative, got " + std::to_string(value));
}

double euclidean_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

// Three significant digits: enough to read, short enough to scan.
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

std::string counted(int n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

// A basis of the same span in reduced row-echelon form, by Gauss–Jordan with
// complete pivoting: each direction has a pivot parameter that no other direction
// uses, which keeps the directions as sparse (as readable) as the span allows.
// Rows of the result are the directions.
Eigen::MatrixXd readable_basis(const Eigen::MatrixXd& null_space) {
  Eigen::MatrixXd rows = null_space.transpose();
  const Eigen::Index k = rows.rows(), p = rows.cols();
  std::vector<bool> pivoted(static_cast<std::size_t>(p), false);
  for (Eigen::Index r = 0; r < k; ++r) {
    Eigen::Index best_row = r, best_col = -1;
    double best = 0.0;
    for (Eigen::Index i = r; i < k; ++i)
      for (Eigen::Index j = 0; j < p; ++j)
        if (!pivoted[static_cast<std::size_t>(j)] && std::abs(rows(i, j)) > best) {
          best = std::abs(rows(i, j));
          best_row = i;
          best_col = j;
        }
    if (best_col < 0) break;  // cannot happen for an orthonormal basis
    rows.row(r).swap(rows.row(best_row));
    rows.row(r) /= rows(r, best_col);
    for (Eigen::Index i = 0; i < k; ++i)
      if (i != r) rows.row(i) -= rows(i, best_col) * rows.row(r);
    pivoted[static_cast<std::size_t>(best_col)] = true;
  }
  return rows;
}

// "1·M_z − 1·M_c": scaled so the largest |coefficient| is 1 and positive (the
// first of equal ones), terms below 1e-3 dropped.
std::string describe_direction(Eigen::VectorXd direction, const std::vector<std::string>& names, int* terms_shown) {
  const double largest = direction.cwiseAbs().maxCoeff();
  Eigen::Index lead = 0;
  while (std::abs(direction(lead)) < largest * (1.0 - 1e-9)) ++lead;
  direction /= direction(lead);
  direction /= direction.cwiseAbs().maxCoeff();
  std::string text;
  *terms_shown = 0;
  for (Eigen::Index j = 0; j < direction.size(); ++j) {
    const double c = direction(j);
    if (std::abs(c) < 1e-3) continue;
    const std::string term = short_number(std::abs(c)) + "·" + names[static_cast<std::size_t>(j)];
    if (text.empty())
      text = (c < 0 ? "−" : "") + term;
    else
      text += (c < 0 ? " − " : " + ") + term;
    ++*terms_shown;
  }
  return text;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::vector<int> group_optima(const std::vector<double>& costs,
                              const std::vector<std::vector<double>>& scaled_estimates, double cost_tolerance,
                              double cost_floor, double distance_tolerance, bool merge_equal_cost) {
  if (costs.size() != scaled_estimates.size())
    throw InputError("group_optima: " + std::to_string(costs.size()) + " costs but " +
                     std::to_string(scaled_estimates.size()) + " estimates");
  require_non_negative(cost_tolerance, "cost_tolerance");
  require_non_negative(cost_floor, "cost_floor");
  require_non_negative(distance_tolerance, "distance_tolerance");

  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < costs.size(); ++i)
    if (std::isfinite(costs[i])) order.push_back(i);
  // Stable: equal costs keep the order of the start index.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return costs[a] < costs[b]; });
  if (!order.empty()) {
    const std::size_t p = scaled_estimates[order.front()].size();
    for (const std::size_t i : order)
      if (scaled_estimates[i].size() != p)
        throw InputError("group_optima: estimate of start " + std::to_string(i) + " has " +
                         std::to_string(scaled_estimates[i].size()) + " parameters, start " +
                         std::to_string(order.front()) + " has " + std::to_string(p));
  }

  std::vector<int> optimum(costs.size(), -1);
  std::vector<std::size_t> best_start;  // per optimum: its lowest-cost start
  const auto cost_matches = [&](double c, std::size_t best) {
    const double c_opt = costs[best];
    return std::abs(c - c_opt) <= cost_tolerance * std::max(std::abs(c_opt), cost_floor);
  };
  for (const std::size_t i : order) {
    if (merge_equal_cost && !best_start.empty() && cost_matches(costs[i], best_start[0])) {
      optimum[i] = 0;
      continue;
    }
    for (std::size_t k = 0; k < best_start.size(); ++k) {
      if (cost_matches(costs[i], best_start[k]) &&
          euclidean_distance(scaled_estimates[i], scaled_estimates[best_start[k]]) <= distance_tolerance) {
        optimum[i] = static_cast<int>(k);
        break;
      }
    }
    if (optimum[i] < 0) {
      optimum[i] = static_cast<int>(best_start.size());
      best_start.push_back(i);
    }
  }
  return optimum;
}

IdentifiabilityReport analyse_identifiability(const Eigen::MatrixXd& S, const std::vector<std::string>& names,
                                              const std::vector<std::vector<double>>& best_optimum_estimates,
                                              double rank_tolerance) {
  const Eigen::Index p = S.cols();
  if (p < 1) throw InputError("analyse_identifiability: the sensitivity matrix has no columns");
  if (static_cast<Eigen::Index>(names.size()) != p)
    throw InputError("analyse_identifiability: " + std::to_string(names.size()) + " names for " + std::to_string(p) +
                     " parameters");
  if (!S.allFinite()) throw InputError("analyse_identifiability: the sensitivity matrix has a non-finite entry");
  require_non_negative(rank_tolerance, "rank_tolerance");
  for (std::size_t s = 0; s < best_optimum_estimates.size(); ++s)
    if (static_cast<Eigen::Index>(best_optimum_estimates[s].size()) != p)
      throw InputError("analyse_identifiability: estimate " + std::to_string(s) + " has " +
                       std::to_string(best_optimum_estimates[s].size()) + " parameters, expected " + std::to_string(p));

  IdentifiabilityReport report;
  Eigen::MatrixXd V = Eigen::MatrixXd::Identity(p, p);  // no residuals: nothing is determined
  if (S.rows() > 0) {
    // Only V is needed. JacobiSVD is accurate to the small singular values that
    // decide the rank; the fully pivoted QR preconditioner is the most robust on
    // rank-deficient S (and, unlike the others, raises no GCC 12
    // -Wmaybe-uninitialized false positive inside Eigen 3.4).
    const Eigen::JacobiSVD<Eigen::MatrixXd, Eigen::FullPivHouseholderQRPreconditioner> svd(S, Eigen::ComputeFullV);
    const Eigen::VectorXd& s = svd.singularValues();
    report.singular_values.assign(s.data(), s.data() + s.size());
    V = svd.matrixV();
  }
  const double s_max = report.singular_values.empty() ? 0.0 : report.singular_values.front();
  for (const double s : report.singular_values)
    if (s_max > 0.0 && s > rank_tolerance * s_max) ++report.rank;
  const Eigen::Index rank = report.rank;
  report.identifiable = V.leftCols(rank);
  report.null_space = V.rightCols(p - rank);

  if (!best_optimum_estimates.empty()) {
    constexpr double kTiny = std::numeric_limits<double>::min();  // only guards a zero median
    for (Eigen::Index j = 0; j < p; ++j) {
      std::vector<double> values;
      for (const auto& estimate : best_optimum_estimates) values.push_back(estimate[static_cast<std::size_t>(j)]);
      const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
      const double spread = *hi - *lo;
      report.spread.push_back(spread);
      report.relative_spread.push_back(spread / std::max(std::abs(median(values)), kTiny));
    }
  }

  // The rank is structure; the starts are practice. A parameter the rank calls
  // determined may still wander over equally good starts when the smallest
  // determined singular value is tiny (budworm case A: c and d, whose ratio alone
  // matters while d·x3² ≫ x1²).
  std::vector<std::string> loose;
  if (!best_optimum_estimates.empty())
    for (Eigen::Index j = 0; j < p; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const bool determined = rank == p || report.null_space.row(j).norm() <= 1e-6;
      if (determined && report.relative_spread[jj] > IdentifiabilityReport::kWeakSpread) {
        report.weakly_determined.push_back(names[jj]);
        loose.push_back(names[jj] + " (" + short_number(100.0 * report.relative_spread[jj]) + " %)");
      }
    }

  // ---- the summary ----
  std::ostringstream out;
  std::vector<std::string> values;
  for (const double s : report.singular_values) values.push_back(short_number(s));
  const std::string numbers = "(rank " + std::to_string(rank) + " of " + std::to_string(p) + "; singular values " +
                              (values.empty() ? "none" : join(values, ", ")) + ")";
  const int pi = static_cast<int>(p), ri = report.rank;
  if (rank == p) {
    out << "The data determine " << (p == 1 ? "the parameter" : "all " + std::to_string(p) + " parameters") << " "
        << numbers << ".\n";
    if (loose.empty())
      out << "Fully identifiable: every parameter is determined by the data.\n";
    else
      out << "Identifiable in principle (full rank), but not every parameter in practice:\n";
  } else if (rank == 0) {
    out << "The data determine none of the " << counted(pi, "parameter", "parameters") << " " << numbers
        << ": the fit does not depend on them.\n";
  } else {
    out << "The data determine " << counted(ri, "combination", "combinations") << " of the "
        << counted(pi, "parameter", "parameters") << " " << numbers << ".\n";
  }
  if (rank < p) {
    // A parameter is determined alone when its unit vector lies in the row
    // space, i.e. has no component in the (orthonormal) null space.
    std::vector<std::string> alone, not_determined;
    for (Eigen::Index j = 0; j < p; ++j)
      (report.null_space.row(j).norm() <= 1e-6 ? alone : not_determined).push_back(names[static_cast<std::size_t>(j)]);
    out << "Determined alone: " << (alone.empty() ? "none" : join(alone, ", ")) << "\n";
    if (rank > 0) {
      // The determined combinations, as few parameters per combination as the row space allows.
      const Eigen::MatrixXd determined = readable_basis(report.identifiable);
      std::vector<std::string> combinations;
      for (Eigen::Index r = 0; r < determined.rows(); ++r) {
        int terms = 0;
        combinations.push_back(describe_direction(determined.row(r).transpose(), names, &terms));
      }
      out << "Determined combinations: " << join(combinations, "; ") << "\n";
    }
    out << "Not determined: " << join(not_determined, ", ") << "\n";
    const Eigen::MatrixXd directions = readable_basis(report.null_space);
    for (Eigen::Index r = 0; r < directions.rows(); ++r) {
      int terms = 0;
      const std::string text = describe_direction(directions.row(r).transpose(), names, &terms);
      if (terms == 1)
        out << "Does not change the fit at all: " << text << "\n";
      else
        out << "These move together without changing the fit: " << text << "\n";
    }
  }
  if (!loose.empty() && rank >= 1) {
    int terms = 0;
    const double s_weak = report.singular_values[static_cast<std::size_t>(rank - 1)];
    out << "Weakly determined: " << join(loose, ", ")
        << " vary across the best optimum's equally good starts. The weakest determined direction, "
        << describe_direction(V.col(rank - 1), names, &terms) << ", has singular value " << short_number(s_weak) << " ("
        << short_number(s_weak / s_max) << " of the largest).\n";
  }
  if (!best_optimum_estimates.empty()) {
    out << "Spread across the best optimum's "
        << counted(static_cast<int>(best_optimum_estimates.size()), "start", "starts")
        << " (max − min, and relative to the median):\n";
    for (Eigen::Index j = 0; j < p; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      out << "  " << names[jj] << ": " << short_number(report.spread[jj]) << " ("
          << short_number(100.0 * report.relative_spread[jj]) << " %)\n";
    }
  }
  report.summary = out.str();
  return report;
}

}  // namespace attain
