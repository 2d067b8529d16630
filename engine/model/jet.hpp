// The forward-mode AD scalar the engine differentiates models with: a value and
// K derivatives in a fixed-size array, every operation a plain loop over K that
// the compiler unrolls and vectorises. It replaced Eigen's AutoDiffScalar, whose
// expression templates cost more than the arithmetic at these sizes (6 to 13
// directions): the RK4 forward sweep with its stage Jacobians took 2.3x the plain
// forward sweep with Eigen's AutoDiffScalar, 1.5x with this one (robot, N = 1000,
// the two kernels timed side by side); Ceres 2.1's Jet measured 11x there. The
// gradient / forward ratios it gives are bench_gradient_cost's (README).
//
// Values are always those of the double operations and std functions on the
// values, so a model evaluated with doubles and with Jets agrees to the last bit.
// Comparisons compare values. Inside a model, `using std::sin;` before calling
// sin lets argument-dependent lookup find these overloads for Jets.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <compare>
#include <limits>
#include <numbers>

namespace attain {

template <int K>
struct Jet {
  static_assert(K > 0, "a Jet has at least one direction");
  // Plain members and a trivial default constructor, as a double has (`Jet x;`
  // is as uninitialised as `double x;`, `Jet x{}` is zero): with std::array members and default
  // initialisers GCC 12 kept the Jets in memory, 3.5x slower per evaluation.
  double a;     // the value
  double v[K];  // its derivatives along the K directions

  Jet() = default;
  // A constant (all derivatives zero), implicit so that constants mix with Jets.
  Jet(double value) : a(value) {  // NOLINT(google-explicit-constructor)
    for (int i = 0; i < K; ++i) v[i] = 0.0;
  }
  // The independent variable of one direction: derivative 1 there, 0 elsewhere.
  Jet(double value, int direction) : a(value) {
    for (int i = 0; i < K; ++i) v[i] = i == direction ? 1.0 : 0.0;
  }

  [[nodiscard]] double value() const { return a; }
  [[nodiscard]] const double* derivatives() const { return v; }
  double* derivatives() { return v; }

  Jet& operator+=(const Jet& b) {
    a += b.a;
    for (int i = 0; i < K; ++i) v[i] += b.v[i];
    return *this;
  }
  Jet& operator-=(const Jet& b) {
    a -= b.a;
    for (int i = 0; i < K; ++i) v[i] -= b.v[i];
    return *this;
  }
  Jet& operator*=(const Jet& b) { return *this = *this * b; }
  Jet& operator/=(const Jet& b) { return *this = *this / b; }
  Jet& operator+=(double b) {
    a += b;
    return *this;
  }
  Jet& operator-=(double b) {
    a -= b;
    return *this;
  }
  Jet& operator*=(double b) {
    a *= b;
    for (int i = 0; i < K; ++i) v[i] *= b;
    return *this;
  }
  Jet& operator/=(double b) { return *this = *this / b; }

  friend Jet operator+(const Jet& x) { return x; }
  friend Jet operator-(const Jet& x) {
    Jet r;
    r.a = -x.a;
    for (int i = 0; i < K; ++i) r.v[i] = -x.v[i];
    return r;
  }
  friend Jet operator+(const Jet& x, const Jet& y) {
    Jet r;
    r.a = x.a + y.a;
    for (int i = 0; i < K; ++i) r.v[i] = x.v[i] + y.v[i];
    return r;
  }
  friend Jet operator-(const Jet& x, const Jet& y) {
    Jet r;
    r.a = x.a - y.a;
    for (int i = 0; i < K; ++i) r.v[i] = x.v[i] - y.v[i];
    return r;
  }
  friend Jet operator*(const Jet& x, const Jet& y) {
    Jet r;
    r.a = x.a * y.a;
    for (int i = 0; i < K; ++i) r.v[i] = x.v[i] * y.a + x.a * y.v[i];
    return r;
  }
  friend Jet operator/(const Jet& x, const Jet& y) {
    Jet r;
    r.a = x.a / y.a;
    const double inverse = 1.0 / y.a;
    for (int i = 0; i < K; ++i) r.v[i] = (x.v[i] - r.a * y.v[i]) * inverse;
    return r;
  }
  friend Jet operator+(const Jet& x, double y) {
    Jet r = x;
    r.a = x.a + y;
    return r;
  }
  friend Jet operator+(double x, const Jet& y) {
    Jet r = y;
    r.a = x + y.a;
    return r;
  }
  friend Jet operator-(const Jet& x, double y) {
    Jet r = x;
    r.a = x.a - y;
    return r;
  }
  friend Jet operator-(double x, const Jet& y) {
    Jet r;
    r.a = x - y.a;
    for (int i = 0; i < K; ++i) r.v[i] = -y.v[i];
    return r;
  }
  friend Jet operator*(const Jet& x, double y) {
    Jet r;
    r.a = x.a * y;
    for (int i = 0; i < K; ++i) r.v[i] = x.v[i] * y;
    return r;
  }
  friend Jet operator*(double x, const Jet& y) {
    Jet r;
    r.a = x * y.a;
    for (int i = 0; i < K; ++i) r.v[i] = x * y.v[i];
    return r;
  }
  friend Jet operator/(const Jet& x, double y) {
    Jet r;
    r.a = x.a / y;
    const double inverse = 1.0 / y;
    for (int i = 0; i < K; ++i) r.v[i] = x.v[i] * inverse;
    return r;
  }
  friend Jet operator/(double x, const Jet& y) {
    Jet r;
    r.a = x / y.a;
    const double factor = -r.a / y.a;
    for (int i = 0; i < K; ++i) r.v[i] = factor * y.v[i];
    return r;
  }

  friend bool operator==(const Jet& x, const Jet& y) { return x.a == y.a; }
  friend bool operator==(const Jet& x, double y) { return x.a == y; }
  friend auto operator<=>(const Jet& x, const Jet& y) { return x.a <=> y.a; }
  friend auto operator<=>(const Jet& x, double y) { return x.a <=> y; }
};

namespace jet_detail {
// f(x) with value `value` and derivative `slope` = f'(x): the chain rule.
template <int K>
Jet<K> chain(const Jet<K>& x, double value, double slope) {
  Jet<K> r;
  r.a = value;
  for (int i = 0; i < K; ++i) r.v[i] = slope * x.v[i];
  return r;
}
// f(x, y) with partial derivatives fx, fy.
template <int K>
Jet<K> chain(const Jet<K>& x, const Jet<K>& y, double value, double fx, double fy) {
  Jet<K> r;
  r.a = value;
  for (int i = 0; i < K; ++i) r.v[i] = fx * x.v[i] + fy * y.v[i];
  return r;
}
}  // namespace jet_detail

template <int K>
Jet<K> abs(const Jet<K>& x) {
  return jet_detail::chain(x, std::fabs(x.a), x.a < 0.0 ? -1.0 : 1.0);
}
template <int K>
Jet<K> fabs(const Jet<K>& x) {
  return abs(x);
}
template <int K>
Jet<K> sqrt(const Jet<K>& x) {
  const double r = std::sqrt(x.a);
  return jet_detail::chain(x, r, 0.5 / r);
}
template <int K>
Jet<K> cbrt(const Jet<K>& x) {
  const double r = std::cbrt(x.a);
  return jet_detail::chain(x, r, 1.0 / (3.0 * r * r));
}
template <int K>
Jet<K> exp(const Jet<K>& x) {
  const double r = std::exp(x.a);
  return jet_detail::chain(x, r, r);
}
template <int K>
Jet<K> expm1(const Jet<K>& x) {
  return jet_detail::chain(x, std::expm1(x.a), std::exp(x.a));
}
template <int K>
Jet<K> log(const Jet<K>& x) {
  return jet_detail::chain(x, std::log(x.a), 1.0 / x.a);
}
template <int K>
Jet<K> log1p(const Jet<K>& x) {
  return jet_detail::chain(x, std::log1p(x.a), 1.0 / (1.0 + x.a));
}
template <int K>
Jet<K> log10(const Jet<K>& x) {
  return jet_detail::chain(x, std::log10(x.a), 1.0 / (x.a * std::numbers::ln10));
}
template <int K>
Jet<K> log2(const Jet<K>& x) {
  return jet_detail::chain(x, std::log2(x.a), 1.0 / (x.a * std::numbers::ln2));
}
template <int K>
Jet<K> sin(const Jet<K>& x) {
  return jet_detail::chain(x, std::sin(x.a), std::cos(x.a));
}
template <int K>
Jet<K> cos(const Jet<K>& x) {
  return jet_detail::chain(x, std::cos(x.a), -std::sin(x.a));
}
template <int K>
Jet<K> tan(const Jet<K>& x) {
  const double r = std::tan(x.a);
  return jet_detail::chain(x, r, 1.0 + r * r);
}
template <int K>
Jet<K> asin(const Jet<K>& x) {
  return jet_detail::chain(x, std::asin(x.a), 1.0 / std::sqrt(1.0 - x.a * x.a));
}
template <int K>
Jet<K> acos(const Jet<K>& x) {
  return jet_detail::chain(x, std::acos(x.a), -1.0 / std::sqrt(1.0 - x.a * x.a));
}
template <int K>
Jet<K> atan(const Jet<K>& x) {
  return jet_detail::chain(x, std::atan(x.a), 1.0 / (1.0 + x.a * x.a));
}
template <int K>
Jet<K> sinh(const Jet<K>& x) {
  return jet_detail::chain(x, std::sinh(x.a), std::cosh(x.a));
}
template <int K>
Jet<K> cosh(const Jet<K>& x) {
  return jet_detail::chain(x, std::cosh(x.a), std::sinh(x.a));
}
template <int K>
Jet<K> tanh(const Jet<K>& x) {
  const double r = std::tanh(x.a);
  return jet_detail::chain(x, r, 1.0 - r * r);
}
template <int K>
Jet<K> asinh(const Jet<K>& x) {
  return jet_detail::chain(x, std::asinh(x.a), 1.0 / std::sqrt(x.a * x.a + 1.0));
}
template <int K>
Jet<K> acosh(const Jet<K>& x) {
  return jet_detail::chain(x, std::acosh(x.a), 1.0 / std::sqrt(x.a * x.a - 1.0));
}
template <int K>
Jet<K> atanh(const Jet<K>& x) {
  return jet_detail::chain(x, std::atanh(x.a), 1.0 / (1.0 - x.a * x.a));
}

namespace jet_detail {
// ∂(x^y)/∂x = y x^(y-1); 0 for y = 0 (x^0 = 1 everywhere, also at x = 0).
inline double base_slope(double x, double y) { return y == 0.0 ? 0.0 : y * std::pow(x, y - 1.0); }
}  // namespace jet_detail
// x^y for a constant exponent: y x^(y-1) dx.
template <int K>
Jet<K> pow(const Jet<K>& x, double y) {
  return jet_detail::chain(x, std::pow(x.a, y), jet_detail::base_slope(x.a, y));
}
namespace jet_detail {
// ∂(x^y)/∂y = x^y log x, defined for x > 0 (and 0 for x = 0 < y); NaN elsewhere,
// where the derivative is undefined.
inline double exponent_slope(double x, double y, double value) {
  if (x > 0.0) return value * std::log(x);
  if (x == 0.0 && y > 0.0) return 0.0;
  return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace jet_detail
template <int K>
Jet<K> pow(double x, const Jet<K>& y) {
  const double r = std::pow(x, y.a);
  return jet_detail::chain(y, r, jet_detail::exponent_slope(x, y.a, r));
}
// An undefined partial (NaN: a negative base, or 0^y for y ≤ 0) makes NaN only the
// directions along which that argument moves, not every direction.
template <int K>
Jet<K> pow(const Jet<K>& x, const Jet<K>& y) {
  const double r = std::pow(x.a, y.a);
  const double fx = jet_detail::base_slope(x.a, y.a);
  const double fy = jet_detail::exponent_slope(x.a, y.a, r);
  Jet<K> out;
  out.a = r;
  for (int i = 0; i < K; ++i) out.v[i] = (x.v[i] != 0.0 ? fx * x.v[i] : 0.0) + (y.v[i] != 0.0 ? fy * y.v[i] : 0.0);
  return out;
}
// atan2(y, x): (x dy - y dx) / (x^2 + y^2), NaN at the origin.
template <int K>
Jet<K> atan2(const Jet<K>& y, const Jet<K>& x) {
  const double s = x.a * x.a + y.a * y.a;
  return jet_detail::chain(y, x, std::atan2(y.a, x.a), x.a / s, -y.a / s);
}
template <int K>
Jet<K> atan2(const Jet<K>& y, double x) {
  return atan2(y, Jet<K>(x));
}
template <int K>
Jet<K> atan2(double y, const Jet<K>& x) {
  return atan2(Jet<K>(y), x);
}
template <int K>
Jet<K> hypot(const Jet<K>& x, const Jet<K>& y) {
  const double r = std::hypot(x.a, y.a);
  return jet_detail::chain(x, y, r, x.a / r, y.a / r);
}
template <int K>
Jet<K> hypot(const Jet<K>& x, double y) {
  return hypot(x, Jet<K>(y));
}
template <int K>
Jet<K> hypot(double x, const Jet<K>& y) {
  return hypot(Jet<K>(x), y);
}
// As std::fmin / std::fmax on the values (a NaN argument loses to a number), with
// the chosen argument's derivatives.
template <int K>
Jet<K> fmin(const Jet<K>& x, const Jet<K>& y) {
  return std::isnan(x.a) || y.a < x.a ? y : x;
}
template <int K>
Jet<K> fmax(const Jet<K>& x, const Jet<K>& y) {
  return std::isnan(x.a) || x.a < y.a ? y : x;
}
template <int K>
Jet<K> fmin(const Jet<K>& x, double y) {
  return fmin(x, Jet<K>(y));
}
template <int K>
Jet<K> fmin(double x, const Jet<K>& y) {
  return fmin(Jet<K>(x), y);
}
template <int K>
Jet<K> fmax(const Jet<K>& x, double y) {
  return fmax(x, Jet<K>(y));
}
template <int K>
Jet<K> fmax(double x, const Jet<K>& y) {
  return fmax(Jet<K>(x), y);
}
// As std::min / std::max (the first argument on a tie), for every mix: with
// `using std::max;`, max(x, 0.0) finds these for a Jet x, as Eigen's AutoDiff had.
template <int K>
Jet<K> min(const Jet<K>& x, const Jet<K>& y) {
  return y.a < x.a ? y : x;
}
template <int K>
Jet<K> max(const Jet<K>& x, const Jet<K>& y) {
  return x.a < y.a ? y : x;
}
template <int K>
Jet<K> min(const Jet<K>& x, double y) {
  return min(x, Jet<K>(y));
}
template <int K>
Jet<K> min(double x, const Jet<K>& y) {
  return min(Jet<K>(x), y);
}
template <int K>
Jet<K> max(const Jet<K>& x, double y) {
  return max(x, Jet<K>(y));
}
template <int K>
Jet<K> max(double x, const Jet<K>& y) {
  return max(Jet<K>(x), y);
}

template <int K>
bool isfinite(const Jet<K>& x) {
  return std::isfinite(x.a);
}
template <int K>
bool isnan(const Jet<K>& x) {
  return std::isnan(x.a);
}
template <int K>
bool isinf(const Jet<K>& x) {
  return std::isinf(x.a);
}

}  // namespace attain

// Eigen matrices of Jets (a model that solves its mass matrix with Eigen, as with
// Eigen's AutoDiffScalar before): the traits Eigen needs, and Jet-double products.
namespace Eigen {
template <int K>
struct NumTraits<attain::Jet<K>> : GenericNumTraits<attain::Jet<K>> {
  using Real = attain::Jet<K>;
  using NonInteger = attain::Jet<K>;
  using Nested = attain::Jet<K>;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1 + K,
    MulCost = 1 + 2 * K
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(NumTraits<double>::dummy_precision()); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
template <int K, typename BinaryOp>
struct ScalarBinaryOpTraits<attain::Jet<K>, double, BinaryOp> {
  using ReturnType = attain::Jet<K>;
};
template <int K, typename BinaryOp>
struct ScalarBinaryOpTraits<double, attain::Jet<K>, BinaryOp> {
  using ReturnType = attain::Jet<K>;
};
}  // namespace Eigen
