// Turns a model written once as a templated right-hand side into an attain::Model
// whose Jacobians come from forward-mode automatic differentiation (attain::Jet,
// engine/model/jet.hpp: fixed-size derivative arrays, no heap allocation).
//
// The model concept (see models/*.hpp):
//   struct MyModel {
//     static constexpr int kStates = ..., kControls = ..., kParameters = ...;
//     static ModelInfo info();
//     static constexpr bool kAutonomous = true;  // optional: f does not depend on t
//                                                // (saves one AD direction)
//     // T: scalar of time, states and controls; P: scalar of the parameters.
//     template <class T, class P>
//     static void rhs(const T& t, const T* x, const T* u, const P* p, T* dx);
//   };
// Inside rhs, write `using std::sin;` before calling sin so that the Jet
// overloads (engine/model/jet.hpp) are found for Jet scalars.
//
// This is the dynamics only. make_autodiff_model<M>() (engine/compiled_model.hpp)
// pairs it with the RK4 integrator compiled for M.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/errors.hpp"
#include "engine/model/jet.hpp"
#include "engine/model/model.hpp"

namespace attain {

template <class M>
class AutoDiffModel final : public Model {
 public:
  static constexpr int n = M::kStates;
  static constexpr int m = M::kControls;
  static constexpr int np = M::kParameters;
  static constexpr bool autonomous = [] {
    if constexpr (requires { M::kAutonomous; }) return M::kAutonomous;
    return false;
  }();
  // AD directions for (x, u, t); t only when f depends on it.
  static constexpr int kXU = n + m + (autonomous ? 0 : 1);

  AutoDiffModel() : Model(M::info()) {
    const ModelInfo& i = info();
    ATTAIN_ASSERT(i.num_states() == n && i.num_controls() == m && i.num_parameters() == np,
                  "model '" + i.name + "': info() names do not match its compile-time dimensions");
  }

  void rhs(double t, const double* x, const double* u, const double* p, double* dx) const override {
    M::template rhs<double, double>(t, x, u, p, dx);
  }

  void rhs_jacobian(double t, const double* x, const double* u, const double* p, double* dx, double* fx, double* fu,
                    double* ft) const override {
    jacobian_xu(t, x, u, p, dx, fx, fu, ft);
  }

  // flatten: the model's rhs and every Jet operation inlined here. GCC left the
  // rhs<Jet> of the robot out of line otherwise, which doubled the cost of its RK4
  // sweep with stage Jacobians.
  [[gnu::flatten]] void rhs_parameter_jacobian(double t, const double* x, const double* u, const double* p, double* dx,
                                               double* fx, double* fp) const override {
    constexpr int K = n + np;
    using J = Jet<K>;
    std::array<J, n> X;
    std::array<J, (m > 0 ? m : 1)> U;
    std::array<J, (np > 0 ? np : 1)> P;
    std::array<J, n> DX;
    for (int i = 0; i < n; ++i) X[i] = J(x[i], i);
    for (int j = 0; j < m; ++j) U[j] = J(u[j]);
    for (int k = 0; k < np; ++k) P[k] = J(p[k], n + k);
    const J T(t);
    M::template rhs<J, J>(T, X.data(), U.data(), P.data(), DX.data());
    for (int i = 0; i < n; ++i) {
      const auto& d = DX[i].derivatives();
      dx[i] = DX[i].value();
      for (int j = 0; j < n; ++j) fx[i + n * j] = d[j];
      for (int k = 0; k < np; ++k) fp[i + n * k] = d[n + k];
    }
  }

  // f and [f_x | f_u | f_t] with the sizes fixed at compile time and rhs inlined:
  // what rhs_jacobian computes, callable without the virtual interface (the
  // compiled RK4 integrator, engine/integrators/rk4_compiled.hpp, calls it per stage).
  [[gnu::flatten]] static void jacobian_xu(double t, const double* x, const double* u, const double* p, double* dx,
                                           double* fx, double* fu, double* ft) {
    // Directions: the n states, the m controls, then time (unless autonomous).
    constexpr int K = kXU;
    using J = Jet<K>;
    std::array<J, n> X;
    std::array<J, (m > 0 ? m : 1)> U;
    std::array<J, n> DX;
    for (int i = 0; i < n; ++i) X[i] = J(x[i], i);
    for (int j = 0; j < m; ++j) U[j] = J(u[j], n + j);
    const J T = time_jet<K>(t);
    M::template rhs<J, double>(T, X.data(), U.data(), p, DX.data());
    for (int i = 0; i < n; ++i) {
      const auto& d = DX[i].derivatives();
      dx[i] = DX[i].value();
      for (int j = 0; j < n; ++j) fx[i + n * j] = d[j];
      for (int j = 0; j < m; ++j) fu[i + n * j] = d[n + j];
      if constexpr (autonomous) {
        if (ft != nullptr) ft[i] = 0.0;  // the compiled RK4 passes none: it knows f_t = 0
      } else {
        ft[i] = d[n + m];
      }
    }
  }

 private:
  // Time as an AD variable (last direction), or a constant for autonomous models.
  template <int K>
  static Jet<K> time_jet(double t) {
    if constexpr (autonomous)
      return Jet<K>(t);
    else
      return Jet<K>(t, n + m);
  }
};

}  // namespace attain
