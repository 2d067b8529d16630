#include "sweeps/parameter_sweep/parameter_grid.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/problems/terminal_problem.hpp"
#include "engine/validate.hpp"

namespace attain {

std::string_view to_string(SweptQuantity q) {
  switch (q) {
    case SweptQuantity::kParameter:
      return "parameter";
    case SweptQuantity::kInitialState:
      return "x0";
    case SweptQuantity::kTarget:
      return "target";
  }
  return "?";
}

std::string_view to_string(AxisSpacing s) {
  switch (s) {
    case AxisSpacing::kListed:
      return "listed";
    case AxisSpacing::kLinear:
      return "linear";
    case AxisSpacing::kLog:
      return "log";
  }
  return "?";
}

std::vector<double> linear_range(double from, double to, int points) {
  if (points == 1) return {from};
  std::vector<double> v;
  for (int k = 0; k < points; ++k) v.push_back(k == points - 1 ? to : from + (to - from) * k / (points - 1));
  return v;
}

std::vector<double> log_range(double from, double to, int points) {
  if (points == 1) return {from};
  std::vector<double> v;
  // Evenly spaced exponents of 10: 0.001 to 1 in 4 points holds 0.01 and 0.1 exactly.
  const double a = std::log10(from), b = std::log10(to);
  for (int k = 0; k < points; ++k)
    v.push_back(k == 0 ? from : k == points - 1 ? to : std::pow(10.0, a + (b - a) * k / (points - 1)));
  return v;
}

std::int64_t ParameterGrid::size() const {
  if (axes.empty()) return 0;
  std::int64_t n = 1;
  for (const SweptAxis& a : axes) {
    const auto k = static_cast<std::int64_t>(a.values.size());
    // Saturate rather than overflow: the size is compared with kLargeGrid.
    n = k != 0 && n > INT64_MAX / k ? INT64_MAX : n * k;
  }
  return n;
}

std::vector<int> ParameterGrid::coordinates(std::int64_t point) const {
  std::vector<int> c(axes.size());
  for (std::size_t a = axes.size(); a-- > 0;) {
    const auto k = static_cast<std::int64_t>(axes[a].values.size());
    c[a] = static_cast<int>(point % k);
    point /= k;
  }
  return c;
}

std::vector<double> ParameterGrid::values(std::int64_t point) const {
  const std::vector<int> c = coordinates(point);
  std::vector<double> v;
  for (std::size_t a = 0; a < axes.size(); ++a) v.push_back(axes[a].values[c[a]]);
  return v;
}

std::string ParameterGrid::describe(std::int64_t point) const {
  const std::vector<double> v = values(point);
  std::ostringstream s;
  for (std::size_t a = 0; a < axes.size(); ++a) s << (a ? ", " : "") << axes[a].name << " = " << format_number(v[a]);
  return s.str();
}

TimeSweepConfig ParameterGrid::config_at(const TimeSweepConfig& base, std::int64_t point) const {
  return config_with(base, values(point));
}

TimeSweepConfig ParameterGrid::config_with(const TimeSweepConfig& base, const std::vector<double>& v) const {
  ATTAIN_ASSERT(v.size() == axes.size(), "one value per axis");
  TimeSweepConfig c = base;
  TerminalProblemData& d = c.problem;
  if (d.parameters.empty()) d.parameters = d.model->info().default_parameters();
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const SweptAxis& ax = axes[a];
    std::vector<double>& into = ax.quantity == SweptQuantity::kParameter      ? d.parameters
                                : ax.quantity == SweptQuantity::kInitialState ? d.x0
                                                                              : d.target;
    into[static_cast<std::size_t>(ax.index)] = v[a];
  }
  return c;
}

void ParameterSweepConfig::validate() const {
  base.validate();
  (void)TerminalProblem::validated(base.problem);
  const ModelInfo& info = base.problem.model->info();
  if (grid.axes.empty())
    throw InputError("parameter_sweep", "sweeps nothing: name a parameter, x0.<state> or target.<state>");
  std::set<std::string> seen;
  for (const SweptAxis& a : grid.axes) {
    const std::string field = "parameter_sweep." + a.name;
    if (!seen.insert(a.name).second) throw InputError(field, "is swept twice");
    const int size = a.quantity == SweptQuantity::kParameter ? info.num_parameters() : info.num_states();
    if (a.index < 0 || a.index >= size)
      throw InputError(field, "index " + std::to_string(a.index) + " is outside the model's " +
                                  std::string(a.quantity == SweptQuantity::kParameter ? "parameters" : "states") +
                                  " (" + std::to_string(size) + ")");
    if (a.values.empty()) throw InputError(field, "has no values");
    for (std::size_t k = 0; k < a.values.size(); ++k)
      if (!std::isfinite(a.values[k]))
        throw InputError(field, "value " + std::to_string(k) + " is " + format_number(a.values[k]) +
                                    ": every swept value must be finite");
    // Increasing, so that a recall finds its neighbours by bisection.
    for (std::size_t k = 1; k < a.values.size(); ++k)
      if (!(a.values[k] > a.values[k - 1]))
        throw InputError(field, "values must increase: " + format_number(a.values[k]) + " follows " +
                                    format_number(a.values[k - 1]));
  }
  const std::int64_t n = grid.size();
  if (n > kLargestGrid)
    throw InputError("parameter_sweep", "the grid has " + std::to_string(n) + " points; at most " +
                                            std::to_string(kLargestGrid) + " can be run");
  if (n > kLargeGrid && !allow_large_grid)
    throw InputError("parameter_sweep", "the grid has " + std::to_string(n) + " points (more than " +
                                            std::to_string(kLargeGrid) +
                                            "), each a whole time sweep; pass --allow-large-grid to run it");
  if (concurrent_points < 1 || concurrent_points > kMostConcurrentPoints)
    throw InputError("parameter_sweep.concurrent_points",
                     std::to_string(concurrent_points) + " must be between 1 and " +
                         std::to_string(kMostConcurrentPoints) + " (each is a thread and a whole sweep's state)");
  // Run-wide task ids are 32-bit: a grid point's sweep takes its grid, the
  // bracket's checks and a few dozen refinement tasks.
  const std::int64_t tasks_per_point = base.points + 200;
  if (n > std::numeric_limits<int>::max() / tasks_per_point)
    throw InputError("parameter_sweep", "the grid has " + std::to_string(n) + " points of about " +
                                            std::to_string(tasks_per_point) +
                                            " terminal problems each: more than 32-bit task ids can number");
}

}  // namespace attain
