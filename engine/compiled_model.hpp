// A model as the problems use it: the dynamics (a Model) paired with the RK4
// integrator that runs them.
//
// Where the integrator is chosen, and why here: the Model interface describes
// dynamics only and knows no integrator (engine/model/ includes nothing from
// engine/integrators/), yet the RK4 sweeps must stay as fast as when the model
// carried them, i.e. run on the right-hand side inlined with compile-time sizes.
// That needs the model's C++ type, which exists only where the model is made.
// So the pairing is made there, once:
//   - make_autodiff_model<M>() (the registry's factory for every built-in model)
//     pairs AutoDiffModel<M> with CompiledRk4<M>;
//   - a ModelPtr made from a bare Model (a plugin implementing only the virtual
//     interface) gets the generic integrator, one virtual call per stage.
// TerminalProblem and every other caller take the integrator from the ModelPtr
// (rk4()); nothing downstream knows which one it is.
//
// ModelPtr keeps the name and the pointer-like use (->, *, bool, get) that the
// callers had when it was a shared_ptr<const Model>. Copies share both parts.
#pragma once

#include <concepts>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <utility>

#include "engine/errors.hpp"
#include "engine/integrators/rk4.hpp"
#include "engine/integrators/rk4_compiled.hpp"
#include "engine/model/autodiff_model.hpp"
#include "engine/model/model.hpp"

namespace attain {

class CompiledModel {
 public:
  CompiledModel() = default;
  CompiledModel(std::nullptr_t) {}  // NOLINT: as a null shared_ptr

  // A model known only through its virtual interface: the generic integrator.
  template <class T>
  requires std::derived_from<T, Model> CompiledModel(
      std::shared_ptr<T> model)  // NOLINT: implicit, like shared_ptr's conversion
      : model_(std::move(model)), rk4_(model_ ? make_generic_rk4(model_) : nullptr) {}

  // The dynamics with the integrator made for them.
  CompiledModel(DynamicsPtr model, Rk4IntegratorPtr rk4) : model_(std::move(model)), rk4_(std::move(rk4)) {
    ATTAIN_ASSERT(!model_ == !rk4_, "CompiledModel: a model needs an integrator and vice versa");
  }

  [[nodiscard]] const Model* get() const { return model_.get(); }
  [[nodiscard]] const Model& operator*() const { return *model_; }
  [[nodiscard]] const Model* operator->() const { return model_.get(); }
  explicit operator bool() const { return static_cast<bool>(model_); }

  [[nodiscard]] const DynamicsPtr& dynamics() const { return model_; }
  [[nodiscard]] const Rk4Integrator& rk4() const { return *rk4_; }

 private:
  DynamicsPtr model_;
  Rk4IntegratorPtr rk4_;
};

using ModelPtr = CompiledModel;

// M written once as a templated right-hand side (see autodiff_model.hpp): its AD
// dynamics and the RK4 integrator compiled for it.
template <class M>
ModelPtr make_autodiff_model() {
  return CompiledModel(std::make_shared<const AutoDiffModel<M>>(), std::make_shared<const CompiledRk4<M>>());
}

}  // namespace attain
