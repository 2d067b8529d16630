// A known input u(t) for identification: piecewise constant (its breakpoints are
// discontinuities the integrator must stop at) or smooth (sums of sines).
#pragma once

#include <vector>

namespace attain {

class InputSignal {
 public:
  InputSignal() = default;
  // One value vector (m) held for all t.
  static InputSignal constant(std::vector<double> u);
  // values[k*m + c] holds on [times[k], times[k+1]) (the last one from times.back() on);
  // times[0] must be 0 and times increasing.
  static InputSignal piecewise_constant(std::vector<double> times, std::vector<double> values, int m);
  // u_c(t) = offset_c + amplitude_c · sin(frequency_c · t + phase_c): smooth, no breakpoints.
  static InputSignal sines(std::vector<double> offset, std::vector<double> amplitude, std::vector<double> frequency,
                           std::vector<double> phase);

  [[nodiscard]] int num_controls() const { return m_; }
  void eval(double t, double* u) const;
  // Value on the segment that starts at breakpoint `segment` (piecewise constant only).
  void segment_value(int segment, double* u) const;
  // The times where u jumps, excluding 0 (empty for a smooth input).
  [[nodiscard]] std::vector<double> breakpoints() const;
  // The same into `out`, reusing its storage (no allocation once it is large enough).
  void breakpoints_into(std::vector<double>& out) const;
  [[nodiscard]] bool is_piecewise_constant() const { return kind_ == Kind::kPiecewise; }

 private:
  enum class Kind { kPiecewise, kSines };
  Kind kind_ = Kind::kPiecewise;
  int m_ = 0;
  std::vector<double> times_{0.0}, values_;
  std::vector<double> offset_, amplitude_, frequency_, phase_;
};

}  // namespace attain
