// Spruce budworm / forest system, thesis eq. (3.6), after Ludwig, Jones and Holling.
// The thesis gives no bound for the removal rate u; the model default is 0 ≤ u ≤ 1
// per year and specs/budworm.toml widens it to 5 so that it never binds
// (see docs/thesis-comparison.md).
#pragma once

#include "engine/model/model_info.hpp"

namespace attain::models {

struct Budworm {
  static constexpr int kStates = 3;      // budworm density, foliage, branch surface
  static constexpr int kControls = 1;    // fractional removal rate
  static constexpr int kParameters = 8;  // a, b, c, d, alpha, beta, gamma, delta
  static constexpr bool kAutonomous = true;

  static ModelInfo info() {
    ModelInfo i;
    i.name = "budworm";
    i.summary = "spruce budworm, foliage and branch surface of a forest";
    i.reference = "Sellami (1988) eq. 3.6; Ludwig, Jones & Holling";
    // Not stiff over an identification's horizon: Dormand–Prince fits specs/identify_budworm_B.toml
    // in a seventh of CVODES BDF's time (both at rtol 1e-8, measured).
    i.stiffness = Stiffness::kNonStiff;
    i.time_unit = "yr";  // the thesis's budworm time is in years
    i.states = {{"B", "larvae/acre", "average budworm density"},
                {"E", "1", "fraction of foliage on the trees (1 = healthy forest)"},
                {"S", "branch area/acre", "average branch surface area per acre"}};
    i.controls = {{{"u", "1/yr", "fractional removal rate of budworm"}, 0.0, 1.0}};
    i.parameters = {{{"a", "1/yr", "budworm intrinsic growth rate"}, 0.5},
                    {{"b", "larvae/branch area", "budworm carrying capacity per branch area"}, 300.0},
                    {{"c", "larvae/acre/yr", "maximum predation rate"}, 10.5},
                    {{"d", "1", "predation half-saturation (per squared branch area)"}, 100.0},
                    {{"alpha", "1/yr", "foliage recovery rate"}, 1.0},
                    {{"beta", "acre branch area/larva/yr", "foliage consumption by budworm"}, 1e-3},
                    {{"gamma", "1/yr", "branch growth rate"}, 1.0},
                    {{"delta", "branch area/acre", "branch carrying capacity at full foliage"}, 3e4}};
    i.example = {{10000.0, 0.20, 3000.0},
                 {1360.0, 0.65, 9087.0},
                 2.0,
                 "thesis §3.4: from [10000, .2, 3000] toward [1360, .65, 9087]"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* p, T* dx) {
    const P &a = p[0], &b = p[1], &c = p[2], &d = p[3];
    const P &alpha = p[4], &beta = p[5], &gamma = p[6], &delta = p[7];
    dx[0] = a * x[0] * (1.0 - x[0] / (b * x[2])) - c * x[0] * x[0] / (d * x[2] * x[2] + x[0] * x[0]) - u[0] * x[0];
    dx[1] = alpha * x[1] * (1.0 - x[1]) - beta * x[0] * x[1] * x[1] / x[2];
    dx[2] = gamma * x[2] * (1.0 - x[2] / (delta * x[1]));
  }
};

}  // namespace attain::models
