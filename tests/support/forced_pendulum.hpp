// A non-autonomous model defined outside models/ (as a plugin would be): a damped
// pendulum with a time-varying gain on its torque. It exercises ∂f/∂t in the
// adjoint, which the shipped (autonomous) models leave at zero.
#pragma once

#include <cmath>

#include "engine/model/model_info.hpp"

namespace attain::testing {

struct ForcedPendulum {
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr int kParameters = 1;

  static ModelInfo info() {
    ModelInfo i;
    i.name = "forced_pendulum";
    i.summary = "pendulum with torque gain 1 + sin(2t)/2 (test model)";
    i.states = {{"angle", "rad", ""}, {"rate", "rad/s", ""}};
    i.controls = {{{"torque", "N m", ""}, -1.0, 1.0}};
    i.parameters = {{{"damping", "1/s", ""}, 0.3}};
    i.example = {{0.5, 0.0}, {-0.2, 0.1}, 2.5, "test"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& t, const T* x, const T* u, const P* p, T* dx) {
    using std::sin;
    dx[0] = x[1];
    dx[1] = -sin(x[0]) - p[0] * x[1] + (1.0 + 0.5 * sin(2.0 * t)) * u[0];
  }
};

}  // namespace attain::testing
