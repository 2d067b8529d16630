// Automelec ACR robot with cylindrical coordinates, thesis eq. (3.1), after
// Geering et al. Friction neglected; hand and load lumped into the point mass m_l.
#pragma once

#include <numbers>

#include "engine/model/model_info.hpp"

namespace attain::models {

struct CylindricalRobot {
  static constexpr int kStates = 4;      // d [m], d' [m/s], θ [rad], θ' [rad/s]
  static constexpr int kControls = 2;    // F [N], T [N m]
  static constexpr int kParameters = 5;  // m_k, m_l, d0, M_z, M_c
  static constexpr bool kAutonomous = true;

  static ModelInfo info() {
    ModelInfo i;
    i.name = "cylindrical_robot";
    i.summary = "cylindrical robot (radial arm on an azimuth axis)";
    i.reference = "Sellami (1988) eq. 3.1; Geering et al.";
    i.stiffness = Stiffness::kNonStiff;
    i.states = {{"d", "m", "radial translation of the arm's centre of gravity"},
                {"d_dot", "m/s", "radial velocity"},
                {"theta", "rad", "azimuth rotation"},
                {"theta_dot", "rad/s", "azimuth angular velocity"}};
    i.controls = {{{"F", "N", "radial force"}, -15.0, 15.0}, {{"T", "N m", "azimuth torque"}, -5.0, 5.0}};
    i.parameters = {{{"m_k", "kg", "mass of the naked arm"}, 3.7},
                    {{"m_l", "kg", "mass of hand and load"}, 4.6},
                    {{"d0", "m", "distance from the load to the arm's centre of gravity"}, 0.37},
                    {{"M_z", "kg m^2", "inertia of the robot without arm about the axis"}, 0.28},
                    {{"M_c", "kg m^2", "inertia of the naked arm about its centre of gravity"}, 0.09}};
    i.example = {{0.15, 0.0, 0.0, 0.0},
                 {0.15, 0.0, std::numbers::pi / 2, 0.0},
                 1.16,
                 "thesis §3.2: rotate by π/2 at rest; reported τ* = 1.16 s"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* p, T* dx) {
    const P& mk = p[0];
    const P& ml = p[1];
    const P& d0 = p[2];
    const P& Mz = p[3];
    const P& Mc = p[4];
    const T r = d0 + x[0];                                      // distance of the load from the axis
    const T inertia = Mz + Mc + mk * x[0] * x[0] + ml * r * r;  // M[x1]
    dx[0] = x[1];
    dx[1] = (u[0] + mk * x[0] * x[3] * x[3] + ml * r * x[3] * x[3]) / (mk + ml);
    dx[2] = x[3];
    dx[3] = (u[1] - 2.0 * mk * x[0] * x[1] * x[3] - 2.0 * ml * r * x[1] * x[3]) / inertia;
  }
};

}  // namespace attain::models
