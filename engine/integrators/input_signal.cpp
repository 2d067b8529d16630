#include "engine/integrators/input_signal.hpp"

#include <algorithm>
#include <cmath>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain {

InputSignal InputSignal::constant(std::vector<double> u) {
  const int m = static_cast<int>(u.size());
  return piecewise_constant({0.0}, std::move(u), m);
}

InputSignal InputSignal::piecewise_constant(std::vector<double> times, std::vector<double> values, int m) {
  if (times.empty() || times[0] != 0.0) throw InputError("input: the first breakpoint must be t = 0");
  for (std::size_t k = 1; k < times.size(); ++k)
    if (!(times[k] > times[k - 1]))
      throw InputError("input: breakpoint times must increase (times[" + std::to_string(k) +
                       "] = " + format_number(times[k]) + ")");
  if (values.size() != times.size() * static_cast<std::size_t>(m))
    throw InputError("input: " + std::to_string(values.size()) + " values for " + std::to_string(times.size()) +
                     " segments of " + std::to_string(m) + " controls");
  require_finite("input values", values);
  InputSignal s;
  s.kind_ = Kind::kPiecewise;
  s.m_ = m;
  s.times_ = std::move(times);
  s.values_ = std::move(values);
  return s;
}

InputSignal InputSignal::sines(std::vector<double> offset, std::vector<double> amplitude, std::vector<double> frequency,
                               std::vector<double> phase) {
  const std::size_t m = offset.size();
  if (amplitude.size() != m || frequency.size() != m || phase.size() != m)
    throw InputError("input: offset, amplitude, frequency and phase need one value per control each");
  for (const auto* v : {&offset, &amplitude, &frequency, &phase}) require_finite("input", *v);
  InputSignal s;
  s.kind_ = Kind::kSines;
  s.m_ = static_cast<int>(m);
  s.offset_ = std::move(offset);
  s.amplitude_ = std::move(amplitude);
  s.frequency_ = std::move(frequency);
  s.phase_ = std::move(phase);
  return s;
}

void InputSignal::segment_value(int segment, double* u) const {
  std::copy_n(values_.begin() + static_cast<std::ptrdiff_t>(segment) * m_, m_, u);
}

void InputSignal::eval(double t, double* u) const {
  if (kind_ == Kind::kSines) {
    for (int c = 0; c < m_; ++c) u[c] = offset_[c] + amplitude_[c] * std::sin(frequency_[c] * t + phase_[c]);
    return;
  }
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  const int seg = std::max(0, static_cast<int>(it - times_.begin()) - 1);
  segment_value(seg, u);
}

void InputSignal::breakpoints_into(std::vector<double>& out) const {
  if (kind_ == Kind::kSines) {
    out.clear();
    return;
  }
  out.assign(times_.begin() + 1, times_.end());
}

std::vector<double> InputSignal::breakpoints() const {
  if (kind_ == Kind::kSines) return {};
  return {times_.begin() + 1, times_.end()};
}

}  // namespace attain
