// Double integrator x1' = x2, x2' = u, |u| ≤ 1: the textbook time-optimal problem.
// From (x0, 0) to the origin the minimum time is 2·sqrt(|x0|), with one switch at half time.
#pragma once

#include "engine/model/model_info.hpp"

namespace attain::models {

struct DoubleIntegrator {
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr int kParameters = 0;
  static constexpr bool kAutonomous = true;

  static ModelInfo info() {
    ModelInfo i;
    i.name = "double_integrator";
    i.summary = "double integrator x1' = x2, x2' = u (known minimum times)";
    i.reference = "e.g. Bryson & Ho §3.9";
    i.stiffness = Stiffness::kNonStiff;
    i.states = {{"x1", "m", "position"}, {"x2", "m/s", "velocity"}};
    i.controls = {{{"u", "m/s^2", "acceleration"}, -1.0, 1.0}};
    i.example = {{1.0, 0.0}, {0.0, 0.0}, 2.0, "from (1, 0) to rest at 0: τ* = 2"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* /*p*/, T* dx) {
    dx[0] = x[1];
    dx[1] = u[0];
  }
};

}  // namespace attain::models
