// Plain description of a model: names, units, dimensions, defaults, bounds.
// Models fill one in; everything that prints, validates or stores a model reads it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace attain {

struct NamedQuantity {
  std::string name;
  std::string unit;         // SI unit, "1" for dimensionless
  std::string description;  // one line, for `attain models`
};

struct Parameter : NamedQuantity {
  double default_value = 0.0;
};

struct Control : NamedQuantity {
  double lower = 0.0;  // default bounds; a spec may override them
  double upper = 0.0;
};

// A model's worked example from the thesis (or, for the test models, the
// classical one): used by `attain simulate` when no initial state is given.
struct ExampleProblem {
  std::vector<double> x0;
  std::vector<double> target;
  double tau = 1.0;  // a final time that is meaningful for the example
  std::string source;
};

// Whether the dynamics are stiff: it chooses an identification's integrator when
// the spec names none (CVODES BDF for stiff or unknown, Dormand–Prince for non-stiff).
enum class Stiffness { kUnknown, kNonStiff, kStiff };

struct ModelInfo {
  std::string name;
  std::string summary;  // one line
  std::string reference;
  std::string time_unit = "s";  // of t and of the final time τ
  std::vector<NamedQuantity> states;
  std::vector<Control> controls;
  std::vector<Parameter> parameters;
  ExampleProblem example;
  Stiffness stiffness = Stiffness::kUnknown;  // a model of one's own: BDF unless it says otherwise

  [[nodiscard]] int num_states() const { return static_cast<int>(states.size()); }
  [[nodiscard]] int num_controls() const { return static_cast<int>(controls.size()); }
  [[nodiscard]] int num_parameters() const { return static_cast<int>(parameters.size()); }
  [[nodiscard]] std::vector<double> default_parameters() const;
  [[nodiscard]] std::vector<double> default_lower() const;
  [[nodiscard]] std::vector<double> default_upper() const;
  // Index of a parameter by name, or -1.
  [[nodiscard]] int parameter_index(const std::string& name) const;
  // Index of a state by name, or -1.
  [[nodiscard]] int state_index(const std::string& name) const;
};

}  // namespace attain
