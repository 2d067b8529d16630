// The functions generated inline models call that std does not provide for
// every mix of doubles and Jets: ipow, pow, atan2, min and max (atan too, for
// symmetry with them). Arguments are doubles or attain::Jets
// (engine/model/jet.hpp); a mix promotes to the Jet. Values are always those of
// the std functions on the values, so a model's double and Jet evaluations agree
// to the last bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "engine/model/jet.hpp"

namespace attain::inline_model {

namespace detail {

template <class A>
struct is_jet : std::false_type {};
template <int K>
struct is_jet<Jet<K>> : std::true_type {};
template <class A>
inline constexpr bool is_jet_v = is_jet<std::remove_cvref_t<A>>::value;

// The scalar of a function of two arguments: the Jet when either is one.
template <class A, class B>
using common_t = std::conditional_t<is_jet_v<A>, std::remove_cvref_t<A>, std::remove_cvref_t<B>>;

template <class A, class B>
constexpr void check_same_jets() {
  if constexpr (is_jet_v<A> && is_jet_v<B>)
    static_assert(std::is_same_v<std::remove_cvref_t<A>, std::remove_cvref_t<B>>,
                  "arguments are Jets of different numbers of directions");
}

}  // namespace detail

// a^K by K-1 multiplications from the left: ipow<3>(a) = (a*a)*a; ipow<0>(a) = 1.
template <int K, class A>
std::remove_cvref_t<A> ipow(const A& a) {
  static_assert(K >= 0, "ipow takes a non-negative exponent");
  using R = std::remove_cvref_t<A>;
  if constexpr (K == 0) {
    return R(1.0);
  } else {
    R result = a;
    for (int k = 1; k < K; ++k) result = result * a;
    return result;
  }
}

// a^b. A Jet exponent contributes a^b log(a) db, defined for a > 0 (and 0 for
// a = 0, b > 0); elsewhere that term is NaN, as the derivative is undefined.
template <class A, class B>
detail::common_t<A, B> pow(const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  if constexpr (!detail::is_jet_v<A> && !detail::is_jet_v<B>) {
    return std::pow(static_cast<double>(a), static_cast<double>(b));
  } else if constexpr (!detail::is_jet_v<B>) {
    return attain::pow(a, static_cast<double>(b));
  } else if constexpr (!detail::is_jet_v<A>) {
    return attain::pow(static_cast<double>(a), b);
  } else {
    return attain::pow(a, b);
  }
}

// atan(a), derivative da / (1 + a^2).
template <class A>
std::remove_cvref_t<A> atan(const A& a) {
  if constexpr (!detail::is_jet_v<A>)
    return std::atan(static_cast<double>(a));
  else
    return attain::atan(a);
}

// atan2(y, x), derivative (x dy - y dx) / (x^2 + y^2) (NaN at the origin).
template <class Y, class X>
detail::common_t<Y, X> atan2(const Y& y, const X& x) {
  detail::check_same_jets<Y, X>();
  using R = detail::common_t<Y, X>;
  if constexpr (!detail::is_jet_v<Y> && !detail::is_jet_v<X>) {
    return std::atan2(static_cast<double>(y), static_cast<double>(x));
  } else {
    return attain::atan2(R(y), R(x));
  }
}

// As std::min and std::max: the first argument on a tie (and its derivatives);
// for Jets, attain::min / attain::max (engine/model/jet.hpp), which keep that rule.
template <class A, class B>
detail::common_t<A, B> min(const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  if constexpr (!detail::is_jet_v<A> && !detail::is_jet_v<B>)
    return std::min<double>(a, b);
  else
    return attain::min(a, b);
}

template <class A, class B>
detail::common_t<A, B> max(const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  if constexpr (!detail::is_jet_v<A> && !detail::is_jet_v<B>)
    return std::max<double>(a, b);
  else
    return attain::max(a, b);
}

// The value of a double or a Jet.
template <class A>
double value_of(const A& a) {
  if constexpr (detail::is_jet_v<A>)
    return a.value();
  else
    return static_cast<double>(a);
}

// floor and ceil: piecewise constant, so of derivative 0 (a Jet of the value).
template <class A>
std::remove_cvref_t<A> floor(const A& a) {
  return std::remove_cvref_t<A>(std::floor(value_of(a)));
}
template <class A>
std::remove_cvref_t<A> ceil(const A& a) {
  return std::remove_cvref_t<A>(std::ceil(value_of(a)));
}

// Conditions are doubles, 1 or 0, whatever the arguments: a condition has no derivative.
template <class A, class B>
double lt(const A& a, const B& b) {
  return value_of(a) < value_of(b) ? 1.0 : 0.0;
}
template <class A, class B>
double le(const A& a, const B& b) {
  return value_of(a) <= value_of(b) ? 1.0 : 0.0;
}
template <class A, class B>
double gt(const A& a, const B& b) {
  return value_of(a) > value_of(b) ? 1.0 : 0.0;
}
template <class A, class B>
double ge(const A& a, const B& b) {
  return value_of(a) >= value_of(b) ? 1.0 : 0.0;
}
template <class A, class B>
double eq(const A& a, const B& b) {
  return value_of(a) == value_of(b) ? 1.0 : 0.0;
}
template <class A, class B>
double ne(const A& a, const B& b) {
  return value_of(a) != value_of(b) ? 1.0 : 0.0;
}
template <class... A>
double logical_and(const A&... a) {
  return ((value_of(a) != 0.0) && ...) ? 1.0 : 0.0;
}
template <class... A>
double logical_or(const A&... a) {
  return ((value_of(a) != 0.0) || ...) ? 1.0 : 0.0;
}
template <class... A>
double logical_xor(const A&... a) {
  return ((value_of(a) != 0.0) + ...) % 2 == 1 ? 1.0 : 0.0;
}
template <class A>
double logical_not(const A& a) {
  return value_of(a) != 0.0 ? 0.0 : 1.0;
}

// condition ? a : b, of the common scalar (the Jet when either is one). Both are evaluated
// by the caller; only the chosen one's derivatives are returned.
template <class C, class A, class B>
detail::common_t<A, B> select(const C& condition, const A& a, const B& b) {
  detail::check_same_jets<A, B>();
  using R = detail::common_t<A, B>;
  return value_of(condition) != 0.0 ? R(a) : R(b);
}

}  // namespace attain::inline_model
