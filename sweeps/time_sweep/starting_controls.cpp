#include "sweeps/time_sweep/starting_controls.hpp"

#include <algorithm>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

void validate_start_kinds(const std::vector<std::string>& kinds, const std::string& field) {
  if (kinds.empty()) throw InputError(field, "is empty: give at least one starting control");
  for (const auto& k : kinds) require_choice(field, k, known_start_kinds());
}

std::vector<double> starting_control(const TerminalProblem& problem, const std::string& kind) {
  const int N = problem.grid().intervals;
  const int m = problem.num_controls();
  const auto& lo = problem.lower_bounds();
  const auto& hi = problem.upper_bounds();
  std::vector<double> u(static_cast<std::size_t>(N) * m);
  for (int j = 0; j < N; ++j)
    for (int c = 0; c < m; ++c) {
      const std::size_t k = static_cast<std::size_t>(j) * m + c;
      const bool first_half = 2 * j < N;
      if (kind == "zero")
        u[k] = std::clamp(0.0, lo[k], hi[k]);
      else if (kind == "upper")
        u[k] = hi[k];
      else if (kind == "lower")
        u[k] = lo[k];
      else if (kind == "bang_up_down")
        u[k] = first_half ? hi[k] : lo[k];
      else if (kind == "bang_down_up")
        u[k] = first_half ? lo[k] : hi[k];
      else
        ATTAIN_ASSERT(false, "starting_control: '" + kind + "' is not a fixed pattern");
    }
  return u;
}

std::vector<double> resample_control(const std::vector<double>& u, int from_intervals, int to_intervals, int m) {
  std::vector<double> v(static_cast<std::size_t>(to_intervals) * m);
  for (int j = 0; j < to_intervals; ++j) {
    // The source interval holding the midpoint of target interval j.
    const int src =
        std::min(from_intervals - 1, static_cast<int>((2.0 * j + 1.0) * from_intervals / (2.0 * to_intervals)));
    for (int c = 0; c < m; ++c) v[static_cast<std::size_t>(j) * m + c] = u[static_cast<std::size_t>(src) * m + c];
  }
  return v;
}

}  // namespace attain
