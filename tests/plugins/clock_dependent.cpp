// A model that claims to be autonomous but whose right-hand side depends on t:
// `attain check-model` must catch it (tests/cli/model_plugins_test.cpp).
#include "models/plugin.hpp"

struct ClaimsAutonomous {
  static constexpr int kStates = 1, kControls = 1, kParameters = 0;
  static constexpr bool kAutonomous = true;  // wrong: f depends on t
  static attain::ModelInfo info() {
    attain::ModelInfo i;
    i.name = "claims_autonomous";
    i.states = {{"x", "1", ""}};
    i.controls = {{{"u", "1", ""}, -1.0, 1.0}};
    i.example = {{0.0}, {1.0}, 1.0, ""};
    return i;
  }
  template <class T, class P>
  static void rhs(const T& t, const T* x, const T* u, const P*, T* dx) {
    dx[0] = u[0] + t * x[0];
  }
};

ATTAIN_MODEL(ClaimsAutonomous)
