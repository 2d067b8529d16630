// What `attain check-model` runs on any model (built-in, library or inline): the
// AD Jacobians and the RK4 adjoint gradient against finite differences, at
// points drawn in the model's own ranges. The tolerance of each comparison comes
// from the difference itself, not from a guess: central differences at steps h
// and 2h give a Richardson estimate of the truncation error, and the rounding
// error is ε·|f|/h; a derivative passes when it agrees with the difference to ten
// times their sum.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/compiled_model.hpp"

namespace attain {

struct DerivativeCheck {
  std::string what;          // "df/dx", "dJ/du (adjoint)", ...
  int compared = 0;          // entries compared
  double max_error = 0.0;    // the largest |derivative − difference|
  double max_allowed = 0.0;  // the tolerance at that entry
  double worst_ratio = 0.0;  // max over entries of error / tolerance (≤ 1: passed)
  bool passed = true;
  std::string note;  // e.g. which entry was worst
};

struct ModelCheckReport {
  std::vector<DerivativeCheck> checks;
  [[nodiscard]] bool passed() const;
};

// points: how many random (t, x, u) points; seed: their draw.
ModelCheckReport check_model(const ModelPtr& model, int points = 5, std::uint64_t seed = 1);

}  // namespace attain
