#include "engine/validate.hpp"

#include <charconv>
#include <cmath>

#include "engine/errors.hpp"

namespace attain {

std::string format_number(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

void require_size(const std::string& field, const std::vector<double>& v, int expected,
                  const std::string& what_it_matches) {
  if (static_cast<int>(v.size()) != expected)
    throw InputError(field, "has " + std::to_string(v.size()) + " values, but " + what_it_matches + " number " +
                                std::to_string(expected));
}

void require_finite(const std::string& field, const std::vector<double>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw InputError(field + "[" + std::to_string(i) + "]", format_number(v[i]) + " is not a finite number");
}

void validate_grid(const TimeGrid& grid) {
  if (!std::isfinite(grid.tau) || grid.tau <= 0.0)
    throw InputError("final time tau = " + format_number(grid.tau) + " must be positive and finite");
  if (grid.intervals < 1)
    throw InputError("controls.intervals", std::to_string(grid.intervals) + " must be at least 1");
  if (grid.steps_per_interval < 1)
    throw InputError("controls.steps_per_interval", std::to_string(grid.steps_per_interval) + " must be at least 1");
}

}  // namespace attain

namespace attain {

std::string list_choices(const std::vector<std::string>& allowed) {
  std::string s;
  for (std::size_t i = 0; i < allowed.size(); ++i)
    s += (i == 0 ? "" : i + 1 == allowed.size() ? " or " : ", ") + ("\"" + allowed[i] + "\"");
  return s;
}

void require_choice(const std::string& field, const std::string& value, const std::vector<std::string>& allowed) {
  for (const auto& a : allowed)
    if (value == a) return;
  throw InputError(field, "'" + value + "' is not one of " + list_choices(allowed));
}

}  // namespace attain
