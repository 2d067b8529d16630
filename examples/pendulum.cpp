// A damped pendulum driven by a bounded torque, as a model library:
//   attain build-model examples/pendulum.cpp -o libpendulum.so
//   attain sweep examples/pendulum_sweep.toml -o pendulum.h5 --models libpendulum.so
// The struct has the form of models/*.hpp: compile-time sizes, info(), and one
// templated right-hand side from which attain derives every Jacobian by AD.
#include <cmath>

#include "models/plugin.hpp"

struct DampedPendulum {
  static constexpr int kStates = 2;      // angle [rad], angular velocity [rad/s]
  static constexpr int kControls = 1;    // torque per inertia [rad/s^2]
  static constexpr int kParameters = 2;  // g/L [1/s^2], damping [1/s]
  static constexpr bool kAutonomous = true;

  static attain::ModelInfo info() {
    attain::ModelInfo i;
    i.name = "damped_pendulum";
    i.summary = "damped pendulum with a bounded torque (examples/pendulum.cpp)";
    i.reference = "attain example";
    i.states = {{"theta", "rad", "angle from the bottom"}, {"omega", "rad/s", "angular velocity"}};
    i.controls = {{{"u", "rad/s^2", "torque over inertia"}, -1.0, 1.0}};
    i.parameters = {{{"g_over_l", "1/s^2", "gravity over length"}, 1.0}, {{"c", "1/s", "damping"}, 0.1}};
    i.example = {{0.0, 0.0}, {0.5, 0.0}, 3.0, "swing from rest at the bottom to 0.5 rad at rest"};
    return i;
  }

  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* p, T* dx) {
    using std::sin;
    dx[0] = x[1];
    dx[1] = u[0] - p[0] * sin(x[0]) - p[1] * x[1];
  }
};

ATTAIN_MODEL(DampedPendulum)
