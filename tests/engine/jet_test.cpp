// attain::Jet (engine/model/jet.hpp): every operation's value is the double
// operation's, bit for bit, and its derivatives are those of central differences.
#include "engine/model/jet.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include "support/finite_difference.hpp"

namespace attain {
namespace {

using J2 = Jet<2>;

struct Case {
  std::string name;
  std::function<J2(const J2&, const J2&)> jet;
  std::function<double(double, double)> value;
  double x, y;  // where: inside every function's domain
};

// Each function once with two Jet arguments (the two directions), and the
// mixes with doubles through the same lambdas where the function takes them.
std::vector<Case> cases() {
  using std::abs, std::sqrt, std::cbrt, std::exp, std::expm1, std::log, std::log1p, std::log10, std::log2, std::sin,
      std::cos, std::tan, std::asin, std::acos, std::atan, std::sinh, std::cosh, std::tanh, std::asinh, std::acosh,
      std::atanh, std::pow, std::atan2, std::hypot, std::fmin, std::fmax;
  auto both = [](auto f) {
    return std::pair{std::function<J2(const J2&, const J2&)>([f](const J2& a, const J2& b) { return f(a, b); }),
                     std::function<double(double, double)>([f](double a, double b) { return f(a, b); })};
  };
  std::vector<Case> c;
  auto add = [&](std::string name, auto f, double x, double y) {
    auto [jet, value] = both(f);
    c.push_back({std::move(name), jet, value, x, y});
  };
  add(
      "x + y", [](const auto& a, const auto& b) { return a + b; }, 0.7, -1.3);
  add(
      "x - y", [](const auto& a, const auto& b) { return a - b; }, 0.7, -1.3);
  add(
      "x * y", [](const auto& a, const auto& b) { return a * b; }, 0.7, -1.3);
  add(
      "x / y", [](const auto& a, const auto& b) { return a / b; }, 0.7, -1.3);
  add(
      "-x + 2", [](const auto& a, const auto&) { return -a + 2.0; }, 0.7, 0.0);
  add(
      "+x", [](const auto& a, const auto&) { return +a; }, 0.7, 0.0);
  add(
      "2 - x", [](const auto& a, const auto&) { return 2.0 - a; }, 0.7, 0.0);
  add(
      "x * 3", [](const auto& a, const auto&) { return a * 3.0; }, 0.7, 0.0);
  add(
      "3 / x", [](const auto& a, const auto&) { return 3.0 / a; }, 0.7, 0.0);
  add(
      "x / 3", [](const auto& a, const auto&) { return a / 3.0; }, 0.7, 0.0);
  add(
      "compound",
      [](const auto& a, const auto& b) {
        auto r = a;
        r += b;
        r *= a;
        r -= 0.5;
        r /= b;
        r *= 2.0;
        r /= 3.0;
        return r;
      },
      0.7, -1.3);
  add(
      "abs", [](const auto& a, const auto&) { return abs(a); }, -0.7, 0.0);
  add(
      "sqrt", [](const auto& a, const auto&) { return sqrt(a); }, 0.7, 0.0);
  add(
      "cbrt", [](const auto& a, const auto&) { return cbrt(a); }, 0.7, 0.0);
  add(
      "exp", [](const auto& a, const auto&) { return exp(a); }, 0.7, 0.0);
  add(
      "expm1", [](const auto& a, const auto&) { return expm1(a); }, 0.7, 0.0);
  add(
      "log", [](const auto& a, const auto&) { return log(a); }, 0.7, 0.0);
  add(
      "log1p", [](const auto& a, const auto&) { return log1p(a); }, 0.7, 0.0);
  add(
      "log10", [](const auto& a, const auto&) { return log10(a); }, 0.7, 0.0);
  add(
      "log2", [](const auto& a, const auto&) { return log2(a); }, 0.7, 0.0);
  add(
      "sin", [](const auto& a, const auto&) { return sin(a); }, 0.7, 0.0);
  add(
      "cos", [](const auto& a, const auto&) { return cos(a); }, 0.7, 0.0);
  add(
      "tan", [](const auto& a, const auto&) { return tan(a); }, 0.7, 0.0);
  add(
      "asin", [](const auto& a, const auto&) { return asin(a); }, 0.7, 0.0);
  add(
      "acos", [](const auto& a, const auto&) { return acos(a); }, 0.7, 0.0);
  add(
      "atan", [](const auto& a, const auto&) { return atan(a); }, 0.7, 0.0);
  add(
      "sinh", [](const auto& a, const auto&) { return sinh(a); }, 0.7, 0.0);
  add(
      "cosh", [](const auto& a, const auto&) { return cosh(a); }, 0.7, 0.0);
  add(
      "tanh", [](const auto& a, const auto&) { return tanh(a); }, 0.7, 0.0);
  add(
      "asinh", [](const auto& a, const auto&) { return asinh(a); }, 0.7, 0.0);
  add(
      "acosh", [](const auto& a, const auto&) { return acosh(a); }, 1.7, 0.0);
  add(
      "atanh", [](const auto& a, const auto&) { return atanh(a); }, 0.7, 0.0);
  add(
      "pow(x, 2.5)", [](const auto& a, const auto&) { return pow(a, 2.5); }, 0.7, 0.0);
  add(
      "pow(2.5, y)", [](const auto&, const auto& b) { return pow(2.5, b); }, 0.0, -1.3);
  add(
      "pow(x, y)", [](const auto& a, const auto& b) { return pow(a, b); }, 0.7, -1.3);
  add(
      "atan2(x, y)", [](const auto& a, const auto& b) { return atan2(a, b); }, 0.7, -1.3);
  add(
      "atan2(x, 2)", [](const auto& a, const auto&) { return atan2(a, 2.0); }, 0.7, 0.0);
  add(
      "atan2(2, y)", [](const auto&, const auto& b) { return atan2(2.0, b); }, 0.0, -1.3);
  add(
      "hypot", [](const auto& a, const auto& b) { return hypot(a, b); }, 0.7, -1.3);
  add(
      "fmin", [](const auto& a, const auto& b) { return fmin(a, b); }, 0.7, -1.3);
  add(
      "fmax", [](const auto& a, const auto& b) { return fmax(a, b); }, 0.7, -1.3);
  add(
      "fmin(x, 0.5)", [](const auto& a, const auto&) { return fmin(a, 0.5); }, 0.7, 0.0);
  add(
      "fmax(0.5, y)", [](const auto&, const auto& b) { return fmax(0.5, b); }, 0.0, -1.3);
  add(
      "hypot(x, 2)", [](const auto& a, const auto&) { return hypot(a, 2.0); }, 0.7, 0.0);
  add(
      "pow(x, 0)", [](const auto& a, const auto&) { return pow(a, 0.0); }, 0.7, 0.0);
  return c;
}

TEST(Jet, ValuesAreTheDoubleOnesAndDerivativesMatchFiniteDifferences) {
  for (const Case& c : cases()) {
    const J2 r = c.jet(J2(c.x, 0), J2(c.y, 1));
    EXPECT_EQ(r.value(), c.value(c.x, c.y)) << c.name;
    const auto fd =
        testing::central_gradient([&](const std::vector<double>& z) { return c.value(z[0], z[1]); }, {c.x, c.y});
    EXPECT_LT(testing::relative_error({r.derivatives()[0], r.derivatives()[1]}, fd), 1e-8) << c.name;
  }
}

TEST(Jet, ConstantsAndDirections) {
  const J2 c(2.5);
  EXPECT_EQ(c.value(), 2.5);
  EXPECT_EQ(c.derivatives()[0], 0.0);
  EXPECT_EQ(c.derivatives()[1], 0.0);
  const J2 x(1.5, 1);
  EXPECT_EQ(x.derivatives()[0], 0.0);
  EXPECT_EQ(x.derivatives()[1], 1.0);
  const J2 zero{};  // value-initialised: zero, as double{} is
  EXPECT_EQ(zero.value(), 0.0);
  EXPECT_EQ(zero.derivatives()[1], 0.0);
}

TEST(Jet, ComparisonsCompareValues) {
  const J2 a(1.0, 0), b(2.0, 1);
  EXPECT_TRUE(a < b);
  EXPECT_TRUE(b > a);
  EXPECT_TRUE(a <= 1.0);
  EXPECT_TRUE(2.0 >= b);
  EXPECT_TRUE(a == 1.0);
  EXPECT_TRUE(a != b);
  EXPECT_TRUE(0.5 < a);
  EXPECT_FALSE(J2(std::nan("")) == J2(std::nan("")));
  EXPECT_TRUE(isnan(J2(std::nan(""))));
  EXPECT_FALSE(isfinite(J2(HUGE_VAL)));
  EXPECT_TRUE(isinf(J2(-HUGE_VAL)));
}

// Eigen's std-like min / max through ADL, as user models wrote them for Eigen's
// AutoDiffScalar: `using std::max; max(x, 0.0)`.
TEST(Jet, MinAndMaxInEveryMixAsStdHasThem) {
  using std::max, std::min;
  const J2 x(0.7, 0), y(-1.3, 1);
  EXPECT_EQ(max(x, 0.0).value(), 0.7);
  EXPECT_EQ(max(x, 0.0).derivatives()[0], 1.0);
  EXPECT_EQ(min(x, 0.0).value(), 0.0);
  EXPECT_EQ(min(x, 0.0).derivatives()[0], 0.0);
  EXPECT_EQ(max(2.0, x).value(), 2.0);
  EXPECT_EQ(min(x, y).derivatives()[1], 1.0);
  EXPECT_EQ(max(x, x * 1.0).derivatives()[0], 1.0);  // a tie: the first
  // A NaN loses to a number in fmin / fmax, as in std.
  EXPECT_EQ(fmin(J2(std::nan("")), 1.0).value(), std::fmin(std::nan(""), 1.0));
  EXPECT_EQ(fmax(1.0, J2(std::nan(""))).value(), std::fmax(1.0, std::nan("")));
}

// A model may solve its mass matrix with Eigen: Eigen matrices of Jets, and
// products with double matrices, differentiate as the scalar code does.
TEST(Jet, EigenMatricesOfJetsDifferentiate) {
  auto solve = [](const auto& q, const auto& w) {
    using S = std::remove_cvref_t<decltype(q)>;
    using std::cos;
    Eigen::Matrix<S, 2, 2> M;
    M << S(2.0) + cos(q), S(0.3) * q, S(0.3) * q, S(1.5);
    const Eigen::Matrix2d B = (Eigen::Matrix2d() << 1.0, -0.5, 0.25, 2.0).finished();
    Eigen::Matrix<S, 2, 1> rhs;
    rhs << w, w * q;
    const Eigen::Matrix<S, 2, 1> a = M.inverse() * (B * rhs);
    return S(a(0) + 2.0 * a(1));
  };
  const double q = 0.4, w = 1.7;
  const J2 r = solve(J2(q, 0), J2(w, 1));
  EXPECT_EQ(r.value(), solve(q, w));
  const auto fd = testing::central_gradient([&](const std::vector<double>& z) { return solve(z[0], z[1]); }, {q, w});
  EXPECT_LT(testing::relative_error({r.derivatives()[0], r.derivatives()[1]}, fd), 1e-8);
}

// Where a derivative is undefined it is NaN, not a number that looks valid.
TEST(Jet, UndefinedDerivativesAreNaN) {
  EXPECT_TRUE(std::isnan(pow(-2.0, J2(0.5, 0)).derivatives()[0]));
  EXPECT_EQ(pow(0.0, J2(2.0, 0)).derivatives()[0], 0.0);  // 0^y for y > 0: the exponent's term is 0
  EXPECT_FALSE(std::isfinite(sqrt(J2(0.0, 0)).derivatives()[0]));
  // ... and only along the directions that move the undefined argument: x^y at
  // x < 0 has no ∂/∂y, but ∂/∂x = y x^(y-1) is defined for an integer y.
  const J2 p = pow(J2(-2.0, 0), J2(3.0, 1));
  EXPECT_EQ(p.derivatives()[0], 12.0);
  EXPECT_TRUE(std::isnan(p.derivatives()[1]));
  EXPECT_EQ(pow(J2(0.0, 0), 0.0).derivatives()[0], 0.0);  // x^0 = 1 at x = 0 too
}

}  // namespace
}  // namespace attain
