// An SBML model (through libsbml) turned into what attain runs: an inline model
// (models/inline: C++ with AD Jacobians, compiled and cached like a spec's [model]),
// the initial state as expressions of the parameters, and the names PEtab's tables
// use. libsbml's types stay in the .cpp.
//
// What an SBML model is made of here:
//   - every species is a state, in the unit its id means in the model's math: its
//     concentration (amount / compartment size) unless hasOnlySubstanceUnits, its
//     amount then. Reactions change it by Σ stoichiometry × rate, divided by the
//     compartment's size for a concentration; a boundary or constant species keeps its
//     initial value (dx = 0) unless a rate rule drives it;
//   - a parameter or compartment with a rate rule is a state too; the other parameters
//     and compartments (their sizes) are the model's parameters, PEtab's to set;
//   - an assignment rule's target is not a variable: its expression is put in wherever
//     it is used (rules, kinetic laws, initial values, PEtab's formulas);
//   - a reaction's local parameters are their numbers; function definitions are
//     expanded by libsbml before anything is read.
// Refused, naming the element and its id: events, delays, algebraic rules, fast
// reactions, conversion factors, variable stoichiometry, a compartment whose size
// changes while species in it are concentrations, and any math outside what the inline
// grammar can say (rateOf, rem, quotient, the distributions, ...). Nothing is dropped.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "models/inline/codegen.hpp"

namespace attain::petab {

// One SBML entity as PEtab sees it.
enum class EntityKind { kState, kParameter, kAssignment };

struct SbmlModel {
  std::string path;
  inline_model::InlineModel model;         // states and parameters under inline names
  std::vector<std::string> state_ids;      // the SBML id of each state
  std::vector<std::string> parameter_ids;  // the SBML id of each parameter (parameter or compartment)
  // Each state's initial value, an expression (inline grammar) of the parameters alone.
  std::vector<inline_model::Equation> initial_values;
  // SBML id -> the inline text it stands for: a state's or parameter's name, or an
  // assignment rule's parenthesized expression of them.
  std::map<std::string, std::string> meaning;
  std::map<std::string, EntityKind> kind;
  // Whether a state is a species (PEtab's condition table sets species' initial values).
  std::vector<bool> state_is_species;

  [[nodiscard]] int state_index(const std::string& id) const;      // -1 when not a state
  [[nodiscard]] int parameter_index(const std::string& id) const;  // -1 when not a parameter
};

// Reads and converts. InputError naming the file, the element and its id for what is
// unsupported or inconsistent, and libsbml's own first errors for a file it cannot read.
SbmlModel read_sbml(const std::string& path);

// How a name in a formula is spelled in the inline grammar: a name or a parenthesized
// expression; throws InputError for a name it does not know.
using NameResolver = std::function<std::string(const std::string& id)>;

// A formula in SBML's Level 3 infix syntax (as PEtab writes its observable and noise
// formulas: `scale * A^2`, `log(x)` natural, `piecewise(1, t < 5, 0)`) as an expression
// of the inline grammar, names resolved by `resolve` ("time" is t unless resolve knows
// it). InputError with libsbml's message and the column for a formula it cannot parse,
// or for math the inline grammar cannot say.
std::string formula_to_expression(const std::string& formula, const NameResolver& resolve);

// A number as the inline grammar reads it back to the same double: the shortest
// round-trip digits, a negative one in parentheses. InputError at `where` when it is not finite.
std::string number_expression(double value, const std::string& where);

// Whether `name` may be an inline model's name as it is (an identifier, no C++ keyword,
// not t nor a function of the grammar).
bool is_inline_name(const std::string& name);

}  // namespace attain::petab
