// The type-erased model the engine works with: the dynamics only (f, its
// Jacobians and the ModelInfo). Integrators are built on top of it (see
// engine/integrators/); nothing here knows about them.
//
// A model is written once, as a templated right-hand side (see models/); the
// adapter in autodiff_model.hpp turns it into this interface, with the
// Jacobians from forward-mode automatic differentiation of that same function.
// All methods are const and touch no shared state, so one Model instance serves
// every thread. The interface is plain pointers so that a model compiled
// outside the engine (a plugin) can implement it.
#pragma once

#include <memory>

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
  virtual void rhs(double t, const double* x, const double* u, const double* p, double* dx) const = 0;

  // dx = f and, column-major: fx (n×n) = ∂f/∂x, fu (n×m) = ∂f/∂u, ft (n) = ∂f/∂t.
  virtual void rhs_jacobian(double t, const double* x, const double* u, const double* p, double* dx, double* fx,
                            double* fu, double* ft) const = 0;

  // dx = f and, column-major: fx (n×n) = ∂f/∂x, fp (n×np) = ∂f/∂p.
  // Used by forward sensitivities for identification.
  virtual void rhs_parameter_jacobian(double t, const double* x, const double* u, const double* p, double* dx,
                                      double* fx, double* fp) const = 0;

 private:
  ModelInfo info_;
};

// Shared ownership of the dynamics alone. What the problems hold is a ModelPtr
// (engine/compiled_model.hpp): the dynamics paired with their RK4 integrator.
using DynamicsPtr = std::shared_ptr<const Model>;

}  // namespace attain
