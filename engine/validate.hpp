// The engine's checks of user-facing values, each naming the field it checks.
#pragma once

#include <string>
#include <vector>

#include "engine/integrators/rk4.hpp"

namespace attain {

// "1.5", "-2", "nan": shortest round-trippable text of a number.
std::string format_number(double v);

void require_size(const std::string& field, const std::vector<double>& v, int expected,
                  const std::string& what_it_matches);
void require_finite(const std::string& field, const std::vector<double>& v);
// τ > 0 and finite, N ≥ 1, s ≥ 1.
void validate_grid(const TimeGrid& grid);

}  // namespace attain
