// Harmonic oscillator x1' = x2, x2' = -ω² x1 + u, |u| ≤ 1, with ω = 1 by default:
// closed-form trajectories under constant control and known minimum times
// (Pontryagin et al.: bang-bang with switches every π/ω).
#pragma once

#include "engine/model/model_info.hpp"

namespace attain::models {

struct HarmonicOscillator {
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr int kParameters = 1;
  static constexpr bool kAutonomous = true;

  static ModelInfo info() {
    ModelInfo i;
    i.name = "harmonic_oscillator";
    i.summary = "harmonic oscillator x1' = x2, x2' = -omega^2 x1 + u";
    i.reference = "Pontryagin et al. (1962) §5";
    i.stiffness = Stiffness::kNonStiff;
    i.states = {{"x1", "1", "position"}, {"x2", "1", "velocity"}};
    i.controls = {{{"u", "1", "force"}, -1.0, 1.0}};
    i.parameters = {{{"omega", "rad/s", "natural frequency"}, 1.0}};
    i.example = {{2.0, 0.0}, {0.0, 0.0}, 3.14159265358979, "from (2, 0) to rest: τ* = π"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* p, T* dx) {
    dx[0] = x[1];
    dx[1] = -p[0] * p[0] * x[0] + u[0];
  }
};

}  // namespace attain::models
