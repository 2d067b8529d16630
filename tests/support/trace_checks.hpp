// Two runs' traces of one task compared field for field, thread time aside (no
// two runs share it): what "results do not depend on the thread count" means for them.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sweeps/campaign/task_trace.hpp"

namespace attain::testing {

inline void expect_same_trace(const TaskTrace& a, const TaskTrace& b, const std::string& label) {
  ASSERT_EQ(a.parameters, b.parameters) << label;
  ASSERT_EQ(a.values.size(), b.values.size()) << label;
  const auto w = static_cast<std::size_t>(a.width());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    if (i % w == TaskTrace::kThreadSeconds) continue;
    if (std::isnan(a.values[i]) && std::isnan(b.values[i])) continue;
    ASSERT_EQ(a.values[i], b.values[i]) << label << ": entry " << i / w << ", field " << i % w;
  }
}

}  // namespace attain::testing
