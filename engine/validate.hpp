// The engine's checks of user-facing values, each naming the field it checks.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/errors.hpp"

#include "engine/integrators/rk4.hpp"

namespace attain {

// "1.5", "-2", "nan": shortest round-trippable text of a number.
std::string format_number(double v);

void require_size(const std::string& field, const std::vector<double>& v, int expected,
                  const std::string& what_it_matches);
void require_finite(const std::string& field, const std::vector<double>& v);
// τ > 0 and finite, N ≥ 1, s ≥ 1.
void validate_grid(const TimeGrid& grid);

// "\"a\", \"b\" or \"c\"": the allowed values of an enumerated option, for messages.
std::string list_choices(const std::vector<std::string>& allowed);
// InputError{field, "'v' is not one of ..."} unless value is allowed.
void require_choice(const std::string& field, const std::string& value, const std::vector<std::string>& allowed);

// The value of an enumerated option: every such option (method, strategy, scale,
// form, sampler, ...) is read by this one function, so that a misspelling always
// names the field and lists what it may be.
template <class E>
E parse_choice(const std::string& field, const std::string& value,
               std::initializer_list<std::pair<std::string_view, E>> choices) {
  std::vector<std::string> allowed;
  for (const auto& [name, e] : choices) {
    if (value == name) return e;
    allowed.emplace_back(name);
  }
  require_choice(field, value, allowed);  // throws
  return choices.begin()->second;
}

}  // namespace attain
