// Horizontal articulated arm with two links (IBM), thesis eq. (3.5) with the
// lumped inertias M1..M4, after Geering et al. Friction neglected. The equations
// are taken exactly as the thesis prints them in chapter III.
#pragma once

#include <cmath>

#include "engine/model/model_info.hpp"

namespace attain::models {

struct TwoLinkArm {
  static constexpr int kStates = 4;      // θ1, θ1', θ2, θ2'
  static constexpr int kControls = 2;    // T1, T2 [N m]
  static constexpr int kParameters = 8;  // L1, L2, ds, ms, mh, Mf, Ms, Mh
  static constexpr bool kAutonomous = true;

  static ModelInfo info() {
    ModelInfo i;
    i.name = "two_link_arm";
    i.summary = "horizontal two-link articulated arm";
    i.reference = "Sellami (1988) eq. 3.5; Geering et al.";
    i.stiffness = Stiffness::kNonStiff;
    i.states = {{"theta1", "rad", "rotation of the inner link"},
                {"theta1_dot", "rad/s", "angular velocity of the inner link"},
                {"theta2", "rad", "rotation of the outer link"},
                {"theta2_dot", "rad/s", "angular velocity of the outer link"}};
    i.controls = {{{"T1", "N m", "torque on the inner link"}, -25.0, 25.0},
                  {{"T2", "N m", "torque on the outer link"}, -9.0, 9.0}};
    i.parameters = {{{"L1", "m", "length of the first link"}, 0.4},
                    {{"L2", "m", "length of the second link"}, 0.25},
                    {{"ds", "m", "distance from the second axis to the second link's centre of gravity"}, 0.125},
                    {{"ms", "kg", "mass of the second link"}, 15.0},
                    {{"mh", "kg", "mass of hand and load"}, 6.0},
                    {{"Mf", "kg m^2", "inertia of the first link about the first axis"}, 1.6},
                    {{"Ms", "kg m^2", "inertia of the second link about the second axis"}, 0.43},
                    {{"Mh", "kg m^2", "inertia of hand and load about the hand"}, 0.01}};
    i.example = {{0.0, 0.0, 0.0, 0.0},
                 {2.0, 0.0, -2.0 * M_PI, 0.0},
                 0.964,
                 "thesis §3.3 case (a): θ1 = 2, θ2 = -2π; reported τ* = .964 s"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* p, T* dx) {
    using std::cos;
    using std::sin;
    const P &L1 = p[0], &L2 = p[1], &ds = p[2], &ms = p[3], &mh = p[4];
    const P &Mf = p[5], &Ms = p[6], &Mh = p[7];
    const P M1 = Ms + L2 * L2 * mh;
    const P M2 = Mf + L1 * L1 * (ms + mh);
    const P M3 = L1 * (ds * ms + L2 * mh);
    const P M4 = M1 + Mh;
    const T c = cos(x[2]);
    const T s = sin(x[2]);
    const T w = x[1] + x[3];
    const T a = u[0] - u[1] + M3 * w * w * s;  // {u1 - u2 + M3 (x2 + x4)^2 sin x3}
    const T b = u[1] - M3 * x[1] * x[1] * s;   // {u2 - M3 x2^2 sin x3}
    const T det = M4 * M2 - M3 * M3 * c * c;
    // det is the mass matrix's determinant, positive for any physical arm. Where it
    // is not (parameters an identification tries, with M3² cos² x3 ≥ M2·M4), eq. 3.5
    // means nothing: NaN makes the integrator call the point infeasible at once
    // instead of integrating into the singularity until it gives up.
    const double domain = det > 0.0 ? 1.0 : std::numeric_limits<double>::quiet_NaN();
    dx[0] = x[1];
    dx[1] = (M4 * a - M3 * b * c) / det * domain;
    dx[2] = x[3];
    dx[3] = ((M2 + M3 * c) * b - (M4 + M3 * c) * a) / det * domain;
  }
};

}  // namespace attain::models
