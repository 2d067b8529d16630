// What an identification's data observe: y = h(t, x, p, q), a function of the state
// x(t), the model's parameters p and the observables' own parameters q (a scale, an
// offset: estimable like the model's). Without one, the data observe the states
// themselves (y = x), as they always have.
//
// The engine needs h and its gradients at the data's times only; where h comes from is
// not its business (models/inline/observables.hpp makes one from expressions in the
// inline-model grammar). Like a Model it is immutable and touches no shared state, so
// one instance serves every thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/model/model_info.hpp"

namespace attain {

class ObservationFunction {
 public:
  ObservationFunction(std::vector<NamedQuantity> outputs, std::vector<Parameter> parameters)
      : outputs_(std::move(outputs)), parameters_(std::move(parameters)) {}
  virtual ~ObservationFunction() = default;
  ObservationFunction(const ObservationFunction&) = delete;
  ObservationFunction& operator=(const ObservationFunction&) = delete;

  // The observables, in the order of the data's columns.
  [[nodiscard]] const std::vector<NamedQuantity>& outputs() const { return outputs_; }
  [[nodiscard]] int num_outputs() const { return static_cast<int>(outputs_.size()); }
  // q: the observables' own parameters, with their default values.
  [[nodiscard]] const std::vector<Parameter>& parameters() const { return parameters_; }
  [[nodiscard]] int num_parameters() const { return static_cast<int>(parameters_.size()); }
  [[nodiscard]] int output_index(const std::string& name) const;
  [[nodiscard]] int parameter_index(const std::string& name) const;

  // y_o = h_o(t, x, p, q); when hx is not null also its gradients ∂h_o/∂x (n values),
  // ∂h_o/∂p (the model's parameters) and ∂h_o/∂q (the observables'). A value it cannot
  // take (log of a negative) is NaN, as the model's own arithmetic would make it.
  virtual double evaluate(int o, double t, const double* x, const double* p, const double* q, double* hx, double* hp,
                          double* hq) const = 0;

 private:
  std::vector<NamedQuantity> outputs_;
  std::vector<Parameter> parameters_;
};

using ObservationPtr = std::shared_ptr<const ObservationFunction>;

inline int ObservationFunction::output_index(const std::string& name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    if (outputs_[i].name == name) return static_cast<int>(i);
  return -1;
}

inline int ObservationFunction::parameter_index(const std::string& name) const {
  for (std::size_t i = 0; i < parameters_.size(); ++i)
    if (parameters_[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace attain
