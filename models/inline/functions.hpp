// The functions generated inline models call that neither std nor Eigen's
// AutoDiff provide for every mix of scalars: ipow, pow, atan2, min, max, and
// atan (Eigen 3.4's AutoDiff has no atan).
// Arguments are doubles or Eigen::AutoDiffScalar ("Jets"), including Eigen's
// AutoDiffScalar expressions (x[0] * p[0] with a Jet x); a mix promotes to the
// Jet's plain type. Values are always those of the std functions on the values,
// so a model's double and Jet evaluations agree to the last bit.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <cmath>
#include <limits>
#include <type_traits>

namespace attain::inline_model {

namespace detail {

template <class A>
struct is_jet : std::false_type {};
template <class D>
struct is_jet<Eigen::AutoDiffScalar<D>> : std::true_type {};
template <class A>
inline constexpr bool is_jet_v = is_jet<std::remove_cvref_t<A>>::value;

// The concrete scalar an argument stands for: a number stays itself; an
// AutoDiffScalar (of an expression or not) becomes the one of its plain vector.
template <class A>
struct plain {
  using type = A;
};
template <class D>
struct plain<Eigen::AutoDiffScalar<D>> {
  using type = typename Eigen::CleanedUpDerType<D>::type;
};
template <class A>
using plain_t = typename plain<std::remove_cvref_t<A>>::type;

// The scalar of a two-argument function: the Jet when either is one.
template <class A, class B>
using common_t = std::conditional_t<is_jet_v<A>, plain_t<A>, plain_t<B>>;

template <class A, class B>
constexpr void check_same_jets() {
  if constexpr (is_jet_v<A> && is_jet_v<B>)
    static_assert(std::is_same_v<plain_t<A>, plain_t<B>>, "arguments are Jets of different derivative types");
}

template <class A>
double value_of(const A& a) {
  if constexpr (is_jet_v<A>) return a.value();
  else return static_cast<double>(a);
}

}  // namespace detail

// a^K by K-1 multiplications from the left: ipow<3>(a) = (a*a)*a; ipow<0>(a) = 1.
template <int K, class A>
detail::plain_t<A> ipow(const A& a) {
  static_assert(K >= 0, "ipow takes a non-negative exponent");
  using R = detail::plain_t<A>;
  if constexpr (K == 0) {
    return R(1.0);
  } else {
    const R base(a);  // an AutoDiffScalar expression is evaluated once
    R result = base;
    for (int k = 1; k < K; ++k) {
      const R product = result * base;  // not result = result * base: no aliasing in Eigen's assignment
      result = product;
    }
    return result;
  }
}

// a^b. A Jet exponent contributes a^b log(a) db, defined for a > 0 (and 0 for
// a = 0, b > 0); elsewhere that term is NaN, as the derivative is undefined.
template <class A, class B>
detail::common_t<A, B> pow(const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  using R = detail::common_t<A, B>;
  if constexpr (!detail::is_jet_v<A> && !detail::is_jet_v<B>) {
    return std::pow(static_cast<double>(a), static_cast<double>(b));
  } else if constexpr (!detail::is_jet_v<B>) {
    return R(Eigen::pow(R(a), static_cast<double>(b)));
  } else {
    const double av = detail::value_of(a);
    const double bv = detail::value_of(b);
    const double value = std::pow(av, bv);
    const R exponent(b);
    R result;
    result.value() = value;
    const double log_factor = av > 0.0                  ? value * std::log(av)
                              : (av == 0.0 && bv > 0.0) ? 0.0
                                                        : std::numeric_limits<double>::quiet_NaN();
    result.derivatives() = exponent.derivatives() * log_factor;
    if constexpr (detail::is_jet_v<A>) {
      const R base(a);
      result.derivatives() += base.derivatives() * (bv * std::pow(av, bv - 1.0));
    }
    return result;
  }
}

// atan(a), derivative da / (1 + a^2).
template <class A>
detail::plain_t<A> atan(const A& a) {
  using R = detail::plain_t<A>;
  if constexpr (!detail::is_jet_v<A>) {
    return std::atan(static_cast<double>(a));
  } else {
    const R argument(a);
    const double value = argument.value();
    R result;
    result.value() = std::atan(value);
    result.derivatives() = argument.derivatives() / (1.0 + value * value);
    return result;
  }
}

// atan2(y, x), derivative (x dy - y dx) / (x^2 + y^2) (NaN at the origin). Eigen's
// own atan2 returns a dynamically sized Jet, hence this one.
template <class Y, class X>
detail::common_t<Y, X> atan2(const Y& y, const X& x) {
  detail::check_same_jets<Y, X>();
  using R = detail::common_t<Y, X>;
  if constexpr (!detail::is_jet_v<Y> && !detail::is_jet_v<X>) {
    return std::atan2(static_cast<double>(y), static_cast<double>(x));
  } else {
    const R yy(y);
    const R xx(x);
    const double yv = yy.value();
    const double xv = xx.value();
    R result;
    result.value() = std::atan2(yv, xv);
    result.derivatives() = (yy.derivatives() * xv - xx.derivatives() * yv) / (xv * xv + yv * yv);
    return result;
  }
}

// As std::min and std::max: the first argument on a tie (and its derivatives).
template <class A, class B>
detail::common_t<A, B> min(const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  using R = detail::common_t<A, B>;
  return detail::value_of(b) < detail::value_of(a) ? R(b) : R(a);
}

template <class A, class B>
detail::common_t<A, B> max(const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  using R = detail::common_t<A, B>;
  return detail::value_of(a) < detail::value_of(b) ? R(b) : R(a);
}

}  // namespace attain::inline_model
