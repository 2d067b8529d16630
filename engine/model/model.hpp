// The type-erased model the engine works with.
//
// A model is written once, as a templated right-hand side (see models/); the
// adapter in autodiff_model.hpp turns it into this interface, with the
// Jacobians from forward-mode automatic differentiation of that same function.
// All methods are const and touch no shared state, so one Model instance serves
// every thread. The interface is plain pointers so that a model compiled
// outside the engine (a plugin) can implement it.
#pragma once

#include <memory>

#include "engine/integrators/rk4_types.hpp"
#include "engine/model/model_info.hpp"

namespace attain {

class Model {
 public:
  explicit Model(ModelInfo info) : info_(std::move(info)) {}
  virtual ~Model() = default;
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  [[nodiscard]] const ModelInfo& info() const { return info_; }
  [[nodiscard]] const std::string& name() const { return info_.name; }
  [[nodiscard]] int num_states() const { return info_.num_states(); }
  [[nodiscard]] int num_controls() const { return info_.num_controls(); }
  [[nodiscard]] int num_parameters() const { return info_.num_parameters(); }

  // dx = f(t, x, u, p).
  virtual void rhs(double t, const double* x, const double* u, const double* p,
                   double* dx) const = 0;

  // dx = f and, column-major: fx (n×n) = ∂f/∂x, fu (n×m) = ∂f/∂u, ft (n) = ∂f/∂t.
  virtual void rhs_jacobian(double t, const double* x, const double* u, const double* p,
                            double* dx, double* fx, double* fu, double* ft) const = 0;

  // The RK4 forward sweep (see integrators/rk4.hpp). The default calls rhs and
  // rhs_jacobian once per stage; the AD adapter overrides it with the same
  // kernel instantiated on the model's inlined right-hand side.
  virtual Rk4Result simulate_rk4(const double* p, const double* x0, const TimeGrid& grid,
                                 const double* u, Rk4Workspace& ws, bool with_jacobians) const;

  // Its reverse sweep, from the Jacobians the forward sweep stored. Not
  // model-specific: the adapter overrides it only to fix n and m at compile time.
  virtual void adjoint_rk4(const TimeGrid& grid, const double* lambda_final, Rk4Workspace& ws,
                           double* grad_u, double* grad_tau, double* grad_x0) const;

  // dx = f and, column-major: fx (n×n) = ∂f/∂x, fp (n×np) = ∂f/∂p.
  // Used by forward sensitivities for identification.
  virtual void rhs_parameter_jacobian(double t, const double* x, const double* u,
                                      const double* p, double* dx, double* fx,
                                      double* fp) const = 0;

 private:
  ModelInfo info_;
};

using ModelPtr = std::shared_ptr<const Model>;

}  // namespace attain
