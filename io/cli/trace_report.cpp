#include "io/cli/trace_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain::cli {

namespace {

std::string number_text(double v) { return std::isfinite(v) ? format_number(v) : (std::isnan(v) ? "nan" : "inf"); }

// The thesis's tables print costs as .903 × 10^1; e-notation reads the same (the cost with
// more digits, so that its last changes show).
std::string sci(double v, int digits = 4) {
  if (!std::isfinite(v)) return number_text(v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
  return buf;
}

}  // namespace

void print_task_trace(std::ostream& os, const TaskTraceTable& t, int every) {
  os << t.id_column << ' ' << t.id << ":";
  for (const auto& [k, v] : t.row) os << ' ' << k << " = " << v << (k == "status" ? "" : ",");
  os << '\n';
  const std::size_t w = t.fields.size(), n = t.entries.size() / std::max<std::size_t>(w, 1);
  if (n == 0) {
    os << (t.traced ? "  no iterations recorded (the task failed before its first)\n"
                    : "  no trace: the run was made with --no-trace\n");
    return;
  }
  // Fixed fields by position (sweeps/campaign/task_trace.hpp); then the parameters.
  constexpr std::size_t kSolve = 0, kIteration = 1, kFixed = 7;
  auto header = [&] {
    const char* head[] = {"iter", "cost", "|proj grad|", "step", "evals", "thread s"};
    os << "  " << std::right << std::setw(5) << head[0] << std::setw(15) << head[1];
    for (int k = 2; k < 6; ++k) os << std::setw(k == 4 ? 7 : 12) << head[k];
    for (std::size_t j = kFixed; j < w; ++j) os << std::setw(12) << t.fields[j].substr(0, 11);
    os << '\n';
  };
  auto value = [&](std::size_t e, std::size_t k) { return t.entries[e * w + k]; };
  const bool several_solves = value(n - 1, kSolve) != value(0, kSolve);
  for (std::size_t e = 0; e < n; ++e) {
    const bool first = e == 0 || value(e, kSolve) != value(e - 1, kSolve);
    const bool last = e + 1 == n || value(e + 1, kSolve) != value(e, kSolve);
    if (first && several_solves) os << "  solve " << number_text(value(e, kSolve)) << '\n';
    if (first && (several_solves || e == 0)) header();
    const auto iteration = static_cast<long long>(value(e, kIteration));
    if (every > 1 && !first && !last && iteration % every != 0) continue;
    os << "  " << std::setw(5) << iteration << std::setw(15) << sci(value(e, 2), 7) << std::setw(12) << sci(value(e, 3))
       << std::setw(12) << sci(value(e, 4)) << std::setw(7) << static_cast<long long>(value(e, 5)) << std::setw(12)
       << std::fixed << std::setprecision(6) << value(e, 6) << std::defaultfloat;
    for (std::size_t j = kFixed; j < w; ++j) os << std::setw(12) << std::setprecision(6) << value(e, j);
    os << std::setprecision(6) << '\n';
  }
}

nlohmann::ordered_json task_trace_json(const TaskTraceTable& t) {
  nlohmann::ordered_json j;
  j[t.id_column] = t.id;
  for (const auto& [k, v] : t.row) j[k] = v;
  j["traced"] = t.traced;
  j["fields"] = t.fields;
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  const std::size_t w = t.fields.size();
  for (std::size_t e = 0; w > 0 && e < t.entries.size() / w; ++e) {
    nlohmann::ordered_json entry = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < w; ++k) {
      const double v = t.entries[e * w + k];
      entry.push_back(std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr));
    }
    entries.push_back(std::move(entry));
  }
  j["entries"] = std::move(entries);
  return j;
}

}  // namespace attain::cli
