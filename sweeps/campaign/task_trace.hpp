// A task's per-iteration trace: for every solve that counts toward its result
// (a sweep task's starting controls in order, then its polish; an identification
// start's or a profile point's one solve), one entry per accepted iterate, the
// start of each solve included. Flat, entries × width doubles, so that the store
// keeps all of a run's traces as one dataset with offsets (docs/results.md).
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "engine/optim/optimizer.hpp"

namespace attain {

struct TaskTrace {
  // An entry's fixed fields, then `parameters` values (an identification's
  // estimates at that iterate, natural units). Evaluations and thread time count
  // from the task's first solve.
  static constexpr std::array<const char*, 7> kFields = {"solve", "iteration",   "cost",          "projected_gradient",
                                                         "step",  "evaluations", "thread_seconds"};
  enum Field { kSolve, kIteration, kCost, kProjectedGradient, kStep, kEvaluations, kThreadSeconds };

  int parameters = 0;
  std::vector<double> values;

  [[nodiscard]] int width() const { return static_cast<int>(kFields.size()) + parameters; }
  [[nodiscard]] std::size_t entries() const { return values.size() / static_cast<std::size_t>(width()); }
  [[nodiscard]] double at(std::size_t entry, int field) const {
    return values[entry * static_cast<std::size_t>(width()) + static_cast<std::size_t>(field)];
  }
  [[nodiscard]] bool empty() const { return values.empty(); }

  // Appends a solve's records; x holds records × parameters values (empty when
  // parameters is 0). Call in the order the solves count.
  void append(int solve, const OptimizerSummary& s, const std::vector<double>& x = {});

 private:
  int evaluations_before_ = 0;  // of the solves appended so far (assembling only)
  double seconds_before_ = 0.0;
};

}  // namespace attain
