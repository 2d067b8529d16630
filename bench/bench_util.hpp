// Timing helpers for the benchmarks: interleaved repetitions, medians, the CPU's name.
#pragma once

#include <algorithm>
#include <chrono>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace attain::bench {

inline std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Seconds per call of f, averaged over enough calls to last about `min_seconds`.
inline double seconds_per_call(const std::function<void()>& f, double min_seconds = 0.02) {
  using clock = std::chrono::steady_clock;
  long calls = 1;
  for (;;) {
    const auto t0 = clock::now();
    for (long i = 0; i < calls; ++i) f();
    const double dt = std::chrono::duration<double>(clock::now() - t0).count();
    if (dt >= min_seconds) return dt / calls;
    calls *= 2;
  }
}

// Runs a and b alternately `reps` times; returns the per-call times of each.
inline std::pair<std::vector<double>, std::vector<double>> interleaved(const std::function<void()>& a,
                                                                       const std::function<void()>& b, int reps) {
  std::vector<double> ta, tb;
  for (int r = 0; r < reps; ++r) {
    ta.push_back(seconds_per_call(a));
    tb.push_back(seconds_per_call(b));
  }
  return {ta, tb};
}

}  // namespace attain::bench
