// The answer of a sweep, first: where the polish certified τ*, that τ* (nine digits)
// is the answer and the grid's, with its tolerance bias and O(τ/N) error, is named
// beside it; otherwise the grid's τ* (or m0 and τ0) as the sweep said.
#pragma once

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "engine/validate.hpp"

namespace attain::cli {

// The sweep's outcome message ("the target is reached: tau* = G (phi ≤ … first in
// [a, b])…") with the certified τ* put first when there is one.
inline std::string answer_first(const std::string& message, bool certified, double polished_tau) {
  const std::string head = "the target is reached: tau* = ";
  if (!certified || !std::isfinite(polished_tau) || message.rfind(head, 0) != 0) return message;
  const std::size_t open = message.find(" (", head.size());
  if (open == std::string::npos) return message;
  std::ostringstream tau;
  tau << std::fixed << std::setprecision(9) << polished_tau;
  return head + tau.str() + " (polished and certified; the grid's " + message.substr(head.size(), open - head.size()) +
         ", " + message.substr(open + 2);
}

// What `show --json` calls the answer's source.
inline const char* answer_source(bool certified) { return certified ? "polished and certified" : "the grid's"; }

}  // namespace attain::cli
