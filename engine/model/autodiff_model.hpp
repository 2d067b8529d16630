// Turns a model written once as a templated right-hand side into an attain::Model
// whose Jacobians come from forward-mode automatic differentiation (Eigen's
// AutoDiffScalar with fixed-size derivative vectors: no heap allocation).
//
// The model concept (see models/*.hpp):
//   struct MyModel {
//     static constexpr int kStates = ..., kControls = ..., kParameters = ...;
//     static ModelInfo info();
//     // T: scalar of time, states and controls; P: scalar of the parameters.
//     template <class T, class P>
//     static void rhs(const T& t, const T* x, const T* u, const P* p, T* dx);
//   };
// Inside rhs, write `using std::sin;` before calling sin so that the AutoDiff
// overloads are found for Jet scalars.
#pragma once

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <array>
#include <memory>
#include <stdexcept>
#include <string>

#include "engine/model/model.hpp"

namespace attain {

template <class M>
class AutoDiffModel final : public Model {
 public:
  static constexpr int n = M::kStates;
  static constexpr int m = M::kControls;
  static constexpr int np = M::kParameters;

  AutoDiffModel() : Model(M::info()) {
    const ModelInfo& i = info();
    if (i.num_states() != n || i.num_controls() != m || i.num_parameters() != np)
      throw std::logic_error("model '" + i.name +
                             "': info() names do not match its compile-time dimensions");
  }

  void rhs(double t, const double* x, const double* u, const double* p,
           double* dx) const override {
    M::template rhs<double, double>(t, x, u, p, dx);
  }

  void rhs_jacobian(double t, const double* x, const double* u, const double* p, double* dx,
                    double* fx, double* fu, double* ft) const override {
    // Directions: the n states, the m controls, then time.
    constexpr int K = n + m + 1;
    using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, K, 1>>;
    std::array<Jet, n> X;
    std::array<Jet, (m > 0 ? m : 1)> U;
    std::array<Jet, n> DX;
    for (int i = 0; i < n; ++i) X[i] = Jet(x[i], K, i);
    for (int j = 0; j < m; ++j) U[j] = Jet(u[j], K, n + j);
    const Jet T(t, K, n + m);
    M::template rhs<Jet, double>(T, X.data(), U.data(), p, DX.data());
    for (int i = 0; i < n; ++i) {
      const auto& d = DX[i].derivatives();
      dx[i] = DX[i].value();
      for (int j = 0; j < n; ++j) fx[i + n * j] = d[j];
      for (int j = 0; j < m; ++j) fu[i + n * j] = d[n + j];
      ft[i] = d[n + m];
    }
  }

  double rhs_vjp(double t, const double* x, const double* u, const double* p, const double* w,
                 double* wx, double* wu) const override {
    constexpr int K = n + m + 1;
    using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, K, 1>>;
    std::array<Jet, n> X;
    std::array<Jet, (m > 0 ? m : 1)> U;
    std::array<Jet, n> DX;
    for (int i = 0; i < n; ++i) X[i] = Jet(x[i], K, i);
    for (int j = 0; j < m; ++j) U[j] = Jet(u[j], K, n + j);
    const Jet T(t, K, n + m);
    M::template rhs<Jet, double>(T, X.data(), U.data(), p, DX.data());
    // The derivative of the scalar wᵀ f along every direction is wᵀ [f_x f_u f_t].
    Eigen::Matrix<double, K, 1> acc = w[0] * DX[0].derivatives();
    for (int i = 1; i < n; ++i) acc += w[i] * DX[i].derivatives();
    for (int j = 0; j < n; ++j) wx[j] = acc[j];
    for (int j = 0; j < m; ++j) wu[j] = acc[n + j];
    return acc[n + m];
  }

  void rhs_parameter_jacobian(double t, const double* x, const double* u, const double* p,
                              double* dx, double* fx, double* fp) const override {
    constexpr int K = n + np;
    using Jet = Eigen::AutoDiffScalar<Eigen::Matrix<double, K, 1>>;
    std::array<Jet, n> X;
    std::array<Jet, (m > 0 ? m : 1)> U;
    std::array<Jet, (np > 0 ? np : 1)> P;
    std::array<Jet, n> DX;
    for (int i = 0; i < n; ++i) X[i] = Jet(x[i], K, i);
    for (int j = 0; j < m; ++j) U[j] = Jet(u[j], Eigen::Matrix<double, K, 1>::Zero());
    for (int k = 0; k < np; ++k) P[k] = Jet(p[k], K, n + k);
    const Jet T(t, Eigen::Matrix<double, K, 1>::Zero());
    M::template rhs<Jet, Jet>(T, X.data(), U.data(), P.data(), DX.data());
    for (int i = 0; i < n; ++i) {
      const auto& d = DX[i].derivatives();
      dx[i] = DX[i].value();
      for (int j = 0; j < n; ++j) fx[i + n * j] = d[j];
      for (int k = 0; k < np; ++k) fp[i + n * k] = d[n + k];
    }
  }
};

template <class M>
ModelPtr make_autodiff_model() {
  return std::make_shared<const AutoDiffModel<M>>();
}

}  // namespace attain
