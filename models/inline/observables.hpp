// Observables written as expressions in a spec (`total = "S + E"`, `signal = "scale*E +
// offset"`), in the inline models' grammar (models/inline/expression.hpp), over the
// model's states and parameters, the observables' own parameters and t.
//
// Why evaluated here rather than compiled into the model's library: an observable is
// wanted at the data's times only (K values per experiment and residual evaluation, not
// at every integrator stage), so compiling it would buy nothing measurable, and evaluated
// it serves every model alike — built-in, a plugin, or inline — with no compile step and
// no change to the plugin interface. The gradients are forward-mode AD all the same: the
// expression is evaluated once per input it uses with attain::Jet<1>, the engine's own AD
// scalar, so the derivative rules (pow at 0, abs, min/max on a tie) are the compiled
// models' to the bit.
#pragma once

#include <string>
#include <vector>

#include "engine/problems/observation.hpp"
#include "models/inline/codegen.hpp"

namespace attain::inline_model {

struct ObservableDefinition {
  NamedQuantity output;  // its name (the data's column) and unit
  Equation formula;      // the expression and where the spec wrote it
};

// h from expressions. Throws InlineModelError (located at the formula) for a bad
// expression, DeclarationError for a bad or repeated name (an observable's own
// parameter may not be named like a state or a model parameter).
[[nodiscard]] ObservationPtr make_expression_observation(const std::vector<ObservableDefinition>& observables,
                                                         const ModelInfo& model,
                                                         const std::vector<Parameter>& own_parameters,
                                                         const std::string& spec_path);

}  // namespace attain::inline_model
