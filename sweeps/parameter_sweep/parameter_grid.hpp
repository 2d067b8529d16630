// The grid of a parameter sweep: model parameters and components of x0 or of the
// target, each over listed values or a linear or logarithmic range, combined as a
// full grid. Point k's coordinates run row-major (the last axis fastest), so the
// values of a quantity over the grid reshape to an array of the axes' sizes.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sweeps/time_sweep.hpp"

namespace attain {

enum class SweptQuantity { kParameter, kInitialState, kTarget };
std::string_view to_string(SweptQuantity q);  // "parameter", "x0", "target"

enum class AxisSpacing { kListed, kLinear, kLog };
std::string_view to_string(AxisSpacing s);  // "listed", "linear", "log"

struct SweptAxis {
  std::string name;  // "m_l", "x0.x1", "target.theta1"
  SweptQuantity quantity = SweptQuantity::kParameter;
  int index = 0;  // into the parameters, x0 or the target
  AxisSpacing spacing = AxisSpacing::kListed;
  std::vector<double> values;  // increasing
  std::string unit;
};

// A linear range with `points` values from `from` to `to` (both included), each
// computed as from + (to − from)·k/(points − 1), so that a grid value is the
// double a spec would write for it (0 to 10 in 51 points holds 4.6 exactly).
std::vector<double> linear_range(double from, double to, int points);
// Logarithmically spaced: from·(to/from)^(k/(points − 1)); from and to of one sign, nonzero.
std::vector<double> log_range(double from, double to, int points);

// More grid points than this need an explicit flag (memory and time: every point
// is a whole time sweep); more than kLargestGrid cannot be run (32-bit task ids).
inline constexpr std::int64_t kLargeGrid = 1'000'000;
inline constexpr std::int64_t kLargestGrid = 10'000'000;
// At most this many grid points' sweeps under way at once (each a thread).
inline constexpr int kMostConcurrentPoints = 4096;

struct ParameterGrid {
  std::vector<SweptAxis> axes;

  [[nodiscard]] std::int64_t size() const;  // the product of the axes' sizes
  [[nodiscard]] std::vector<int> coordinates(std::int64_t point) const;
  [[nodiscard]] std::vector<double> values(std::int64_t point) const;
  // "m_l = 5.2, x0.x1 = 0.5"
  [[nodiscard]] std::string describe(std::int64_t point) const;
  // The base sweep with point's values written into its problem.
  [[nodiscard]] TimeSweepConfig config_at(const TimeSweepConfig& base, std::int64_t point) const;
  // The same with any values, one per axis (a recalled policy's problem).
  [[nodiscard]] TimeSweepConfig config_with(const TimeSweepConfig& base, const std::vector<double>& values) const;
};

struct ParameterSweepConfig {
  TimeSweepConfig base;  // the sweep every grid point runs, with its values written in
  ParameterGrid grid;
  // Grid points whose sweeps are under way at once; their rounds are pooled. It
  // sets how wide each pooled round is, not any result.
  int concurrent_points = 32;
  bool allow_large_grid = false;  // more than kLargeGrid points
  // Each point's τ* polished by switching times and certified, as a single sweep's is
  // (sweeps/time_sweep/polish.hpp): the policy then holds the polished τ* and switching
  // times, which is what a recall interpolates.
  bool polish = true;

  // Checks every field (the base sweep and its problem; the axes: names, indices,
  // finite values, the grid's size); throws InputError naming the offending one.
  // A grid point differs from the base only in finite values at checked indices,
  // so its problem is valid when the base's is.
  void validate() const;
};

}  // namespace attain
