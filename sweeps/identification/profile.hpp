// Profile likelihoods: for each parameter θ_j, the least cost over the others with
// θ_j held at each value of a walk from the best estimate, in both directions, until
// the likelihood-ratio threshold or the bound is crossed. A profile that stays below
// the threshold across its bounds is a non-identifiable direction mapped as a whole
// curve through parameter space (the other parameters' path along it), which the
// rank and null space at the best estimate describe only at one point.
//
// The walks run as rounds of the campaign executor, round r holding step r of every
// walk still going (each warm-started from its walk's previous point): the points
// are a function of the config alone, whatever the thread count.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/problems/identification_problem.hpp"
#include "sweeps/campaign/task_status.hpp"
#include "sweeps/identification/multistart.hpp"

namespace attain {

// A linear combination of the estimated parameters, Σ w_j α_j in their own units
// (the robot's m_k + m_l), profiled like a parameter: each point holds its value
// and re-optimises the parameters under that constraint.
struct ProfileCombination {
  std::string name;             // as the user wrote it, e.g. "m_k+m_l"
  std::vector<double> weights;  // one per estimated parameter

  // Σ w_j α_j at the natural parameters alpha.
  [[nodiscard]] double value(const std::vector<double>& alpha) const {
    double v = 0.0;
    for (std::size_t j = 0; j < weights.size(); ++j) v += weights[j] * alpha[j];
    return v;
  }
};

struct ProfileConfig {
  MultiStartConfig identification;  // the problem, the local method and its options, the threads
  std::vector<double> theta_hat;    // the best estimate, on the search scale θ
  double best_cost = std::numeric_limits<double>::quiet_NaN();  // J there
  // The Gauss–Newton Hessian SᵀS there (q × q), optional: its inverse's diagonal
  // sets each walk's first step (a quarter of the interval it predicts), so that a
  // steep profile is not stepped over.
  std::vector<double> hessian;
  std::vector<int> parameters;  // indices into the estimated parameters; empty: all (unless combinations)
  std::vector<ProfileCombination> combinations;  // profiled too, as indices q, q + 1, ...
  double level = 0.95;                           // confidence level of the threshold
  double step = 0.02;                            // a walk's step, as a fraction of the parameter's θ range
  int max_steps = 100;                           // per direction

  void validate() const;  // InputError naming the field ("profile.level", ...)
};

// The χ² quantile with one degree of freedom at `level` ∈ (0, 1).
double chi2_quantile_1(double level);

// How far above the best J a profile may rise: χ²₁(level)/2 for a Gaussian
// likelihood (J = −ln L − c); for least squares the same in units of the residual
// variance s² = 2J*/(N − q) estimated from the fit, and at least the multistart's
// own "equally good" (cost_tolerance · max(J*, cost_floor)), which is all a fit of
// noise-free data can offer.
double profile_threshold(const ProfileConfig& config);

// What a profile holds: an estimated parameter j < q (its value θ_j on the search
// scale), or combination m as index q + m (its value Σ w α in natural units).
struct ProfilePoint : TaskRecord {
  int parameter = 0;  // index into the estimated parameters, or q + m for combination m
  int direction = 0;  // −1 down, +1 up
  int step = 0;       // 1, 2, ... along the walk
  double value = std::numeric_limits<double>::quiet_NaN();  // θ_j held (a combination's value)
  std::vector<double> theta;  // every parameter at the optimum over the others (θ_j = value)
  double cost = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  int evaluations = 0;
};

// How a profile's walk in one direction ended.
enum class IntervalEnd {
  kCrossed,  // the threshold was crossed: a finite end
  kBound,    // flat to the parameter's bound: open
  kFailed,   // a point failed: open
  kSteps,    // max_steps reached below the threshold: open
};
inline constexpr IntervalEnd kIntervalEnds[] = {IntervalEnd::kCrossed, IntervalEnd::kBound, IntervalEnd::kFailed,
                                                IntervalEnd::kSteps};
const char* to_string(IntervalEnd end);  // "crossed", "bound", "failed", "steps"

struct ParameterProfile {
  int parameter = 0;
  std::vector<int> points;  // indices into ProfileOutcome::points, by value (the best estimate is -1)
  // The confidence interval on θ where the profile crosses the threshold (linear
  // in √ΔJ between the points around the crossing, exact for a quadratic profile);
  // NaN where the walk reached the bound, or failed, without crossing: open.
  double lower = std::numeric_limits<double>::quiet_NaN();
  double upper = std::numeric_limits<double>::quiet_NaN();
  IntervalEnd lower_end = IntervalEnd::kFailed, upper_end = IntervalEnd::kFailed;
};

struct ProfileOutcome {
  std::vector<ProfilePoint> points;        // by id (round-major)
  std::vector<ParameterProfile> profiles;  // in the order of config.parameters
  double threshold = 0.0;                  // ΔJ
  int rounds = 0;
};

using ProfileSink = std::function<void(const ProfilePoint&)>;

// A combination's gradient with respect to θ at α, and its variance gᵀ H⁺ g from the
// Gauss–Newton Hessian (on θ): +inf when g leans on a direction H does not determine.
std::vector<double> combination_gradient(const IdentificationProblem& p, const ProfileCombination& c,
                                         const std::vector<double>& alpha);
double combination_variance(const Eigen::MatrixXd& H, const std::vector<double>& g);

ProfileOutcome run_profiles(const ProfileConfig& config, const ProfileSink& sink = {},
                            const std::vector<ProfilePoint>* resume = nullptr, const std::function<bool()>& stop = {});

}  // namespace attain
