// Central finite differences, shared by every derivative check in the suite.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace attain::testing {

// Step for central differences of a smooth function of x: the cube root of
// machine epsilon balances truncation (O(h²)) against rounding (O(eps/h)).
inline double central_step(double x) { return 6e-6 * std::max(1.0, std::abs(x)); }

// ∂f/∂x by central differences.
inline std::vector<double> central_gradient(const std::function<double(const std::vector<double>&)>& f,
                                            std::vector<double> x) {
  std::vector<double> g(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi = x[i];
    const double h = central_step(xi);
    x[i] = xi + h;
    const double fp = f(x);
    x[i] = xi - h;
    const double fm = f(x);
    x[i] = xi;
    g[i] = (fp - fm) / (2.0 * h);
  }
  return g;
}

// max_i |a_i − b_i| / max_i |b_i|: the error of a relative to the scale of b.
inline double relative_error(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num = std::max(num, std::abs(a[i] - b[i]));
    den = std::max(den, std::abs(b[i]));
  }
  return den > 0.0 ? num / den : num;
}

}  // namespace attain::testing
