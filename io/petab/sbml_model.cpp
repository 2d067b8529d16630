// SBML through libsbml into an inline model (see sbml_model.hpp for what is read and
// what is refused).
#include "io/petab/sbml_model.hpp"

// Debian builds libsbml without its C++ namespace: its names are global (::Model, ::AST_PLUS).
#include <sbml/SBMLTypes.h>
#include <sbml/conversion/ConversionProperties.h>
#include <sbml/math/L3Parser.h>
#include <sbml/math/L3ParserSettings.h>

#include <charconv>
#include <fstream>
#include <cmath>
#include <memory>
#include <set>
#include <system_error>

#include "engine/errors.hpp"
#include "models/inline/expression.hpp"

namespace attain::petab {

namespace {

using ::ASTNode;

std::string infix(const ASTNode* node) {
  char* text = ::SBML_formulaToL3String(node);
  std::string result = text != nullptr ? text : "?";
  std::free(text);  // NOLINT(cppcoreguidelines-no-malloc): libsbml's allocation
  return result;
}

// MathML into the inline grammar. `where` names the element ("kinetic law of reaction 'r1'").
class MathWriter {
 public:
  MathWriter(const NameResolver& resolve, std::string where) : resolve_(resolve), where_(std::move(where)) {}

  std::string write(const ASTNode* node, int depth = 0) {
    if (node == nullptr) throw InputError(where_ + ": math is missing");
    if (depth > inline_model::kMaxNesting)
      throw InputError(where_ + ": math nested deeper than " + std::to_string(inline_model::kMaxNesting) + " levels");
    const unsigned children = node->getNumChildren();
    const auto child = [&](unsigned k) { return "(" + write(node->getChild(k), depth + 1) + ")"; };
    const auto call = [&](const std::string& function) {
      std::string text = function + "(";
      for (unsigned k = 0; k < children; ++k) text += (k ? ", " : "") + write(node->getChild(k), depth + 1);
      return text + ")";
    };
    const auto one = [&](const std::string& function) {
      need(node, children == 1);
      return function + "(" + write(node->getChild(0), depth + 1) + ")";
    };
    const auto reciprocal = [&](const std::string& function) {
      need(node, children == 1);
      return "(1 / " + function + "(" + write(node->getChild(0), depth + 1) + "))";
    };
    const auto of_reciprocal = [&](const std::string& function) {
      need(node, children == 1);
      return function + "(1 / (" + write(node->getChild(0), depth + 1) + "))";
    };
    switch (node->getType()) {
      case ::AST_PLUS:
      case ::AST_TIMES: {
        const bool plus = node->getType() == ::AST_PLUS;
        if (children == 0) return plus ? "0" : "1";
        std::string text = child(0);
        for (unsigned k = 1; k < children; ++k) text += (plus ? " + " : " * ") + child(k);
        return "(" + text + ")";
      }
      case ::AST_MINUS:
        need(node, children == 1 || children == 2);
        return children == 1 ? "(-" + child(0) + ")" : "(" + child(0) + " - " + child(1) + ")";
      case ::AST_DIVIDE:
        need(node, children == 2);
        return "(" + child(0) + " / " + child(1) + ")";
      case ::AST_POWER:
      case ::AST_FUNCTION_POWER: {
        need(node, children == 2);
        // A literal exponent stays a literal, so that x^2 is x*x (as the inline grammar's).
        const ASTNode* exponent = node->getChild(1);
        const std::string power =
            exponent->isNumber() && exponent->getReal() >= 0 ? write(exponent, depth + 1) : child(1);
        return "(" + child(0) + " ^ " + power + ")";
      }
      case ::AST_INTEGER:
        return number_expression(static_cast<double>(node->getInteger()), where_);
      case ::AST_REAL:
      case ::AST_REAL_E:
      case ::AST_RATIONAL:
      case ::AST_NAME_AVOGADRO:
        return number_expression(node->getReal(), where_);
      case ::AST_CONSTANT_E:
        return number_expression(std::exp(1.0), where_);
      case ::AST_CONSTANT_PI:
        return number_expression(M_PI, where_);
      case ::AST_CONSTANT_TRUE:
        return "1";
      case ::AST_CONSTANT_FALSE:
        return "0";
      case ::AST_NAME_TIME:
        return "t";
      case ::AST_NAME: {
        const std::string name = node->getName() != nullptr ? node->getName() : "";
        try {
          return resolve_(name);
        } catch (const InputError& e) {
          throw InputError(where_ + ": " + e.what());
        }
      }
      case ::AST_FUNCTION_ABS:
        return one("abs");
      case ::AST_FUNCTION_ARCCOS:
        return one("acos");
      case ::AST_FUNCTION_ARCCOSH:
        return one("acosh");
      case ::AST_FUNCTION_ARCSIN:
        return one("asin");
      case ::AST_FUNCTION_ARCSINH:
        return one("asinh");
      case ::AST_FUNCTION_ARCTAN:
        return one("atan");
      case ::AST_FUNCTION_ARCTANH:
        return one("atanh");
      case ::AST_FUNCTION_CEILING:
        return one("ceil");
      case ::AST_FUNCTION_FLOOR:
        return one("floor");
      case ::AST_FUNCTION_COS:
        return one("cos");
      case ::AST_FUNCTION_COSH:
        return one("cosh");
      case ::AST_FUNCTION_SIN:
        return one("sin");
      case ::AST_FUNCTION_SINH:
        return one("sinh");
      case ::AST_FUNCTION_TAN:
        return one("tan");
      case ::AST_FUNCTION_TANH:
        return one("tanh");
      case ::AST_FUNCTION_EXP:
        return one("exp");
      case ::AST_FUNCTION_LN:
        return one("log");
      case ::AST_FUNCTION_SEC:
        return reciprocal("cos");
      case ::AST_FUNCTION_CSC:
        return reciprocal("sin");
      case ::AST_FUNCTION_COT:
        return reciprocal("tan");
      case ::AST_FUNCTION_SECH:
        return reciprocal("cosh");
      case ::AST_FUNCTION_CSCH:
        return reciprocal("sinh");
      case ::AST_FUNCTION_COTH:
        return reciprocal("tanh");
      case ::AST_FUNCTION_ARCSEC:
        return of_reciprocal("acos");
      case ::AST_FUNCTION_ARCCSC:
        return of_reciprocal("asin");
      case ::AST_FUNCTION_ARCCOT:
        return of_reciprocal("atan");
      case ::AST_FUNCTION_ARCSECH:
        return of_reciprocal("acosh");
      case ::AST_FUNCTION_ARCCSCH:
        return of_reciprocal("asinh");
      case ::AST_FUNCTION_ARCCOTH:
        return of_reciprocal("atanh");
      case ::AST_FUNCTION_LOG: {
        // log(x) is decimal in MathML; log(b, x) is to base b (libsbml puts the base first).
        if (children == 1) return one("log10");
        need(node, children == 2);
        const ASTNode* base = node->getChild(0);
        if (base->isNumber() && base->getReal() == 10.0) return "log10(" + write(node->getChild(1), depth + 1) + ")";
        return "(log(" + write(node->getChild(1), depth + 1) + ") / log(" + write(base, depth + 1) + "))";
      }
      case ::AST_FUNCTION_ROOT: {
        if (children == 1) return one("sqrt");
        need(node, children == 2);
        const ASTNode* degree = node->getChild(0);
        if (degree->isNumber() && degree->getReal() == 2.0) return "sqrt(" + write(node->getChild(1), depth + 1) + ")";
        return "pow(" + write(node->getChild(1), depth + 1) + ", 1 / (" + write(degree, depth + 1) + "))";
      }
      case ::AST_FUNCTION_PIECEWISE:
        need(node, children >= 1);
        return call("piecewise");
      case ::AST_FUNCTION_MAX:
      case ::AST_FUNCTION_MIN: {
        need(node, children >= 1);
        const std::string function = node->getType() == ::AST_FUNCTION_MAX ? "max" : "min";
        std::string text = write(node->getChild(children - 1), depth + 1);
        for (unsigned k = children - 1; k-- > 0;)
          text = function + "(" + write(node->getChild(k), depth + 1) + ", " + text + ")";
        return text;
      }
      case ::AST_LOGICAL_AND:
        return children == 0 ? "1" : call("and");
      case ::AST_LOGICAL_OR:
        return children == 0 ? "0" : call("or");
      case ::AST_LOGICAL_XOR:
        return children == 0 ? "0" : call("xor");
      case ::AST_LOGICAL_NOT:
        return one("not");
      case ::AST_LOGICAL_IMPLIES:
        need(node, children == 2);
        return "or(not(" + write(node->getChild(0), depth + 1) + "), " + write(node->getChild(1), depth + 1) + ")";
      case ::AST_RELATIONAL_EQ:
      case ::AST_RELATIONAL_GEQ:
      case ::AST_RELATIONAL_GT:
      case ::AST_RELATIONAL_LEQ:
      case ::AST_RELATIONAL_LT:
      case ::AST_RELATIONAL_NEQ: {
        const ::ASTNodeType_t type = node->getType();
        const std::string function = type == ::AST_RELATIONAL_EQ    ? "eq"
                                     : type == ::AST_RELATIONAL_GEQ ? "ge"
                                     : type == ::AST_RELATIONAL_GT  ? "gt"
                                     : type == ::AST_RELATIONAL_LEQ ? "le"
                                     : type == ::AST_RELATIONAL_LT  ? "lt"
                                                                    : "ne";
        need(node, children >= 2 && (type != ::AST_RELATIONAL_NEQ || children == 2));
        // MathML's a < b < c is a < b and b < c.
        std::string text;
        for (unsigned k = 0; k + 1 < children; ++k)
          text += (k ? ", " : "") + function + "(" + write(node->getChild(k), depth + 1) + ", " +
                  write(node->getChild(k + 1), depth + 1) + ")";
        return children == 2 ? text : "and(" + text + ")";
      }
      default:
        throw InputError(where_ + ": the math '" + infix(node) + "' is not supported (" +
                         (node->getType() == ::AST_FUNCTION_DELAY ? "delay" : "its operator") +
                         " has no counterpart in attain's models)");
    }
  }

 private:
  void need(const ASTNode* node, bool holds) const {
    if (!holds) throw InputError(where_ + ": '" + infix(node) + "' has the wrong number of arguments");
  }

  const NameResolver& resolve_;
  std::string where_;
};

std::string in_quotes(const std::string& id) { return "'" + id + "'"; }

class Importer {
 public:
  Importer(const std::string& path, ::Model& model) : path_(path), m_(model) {}

  SbmlModel run() {
    refuse_unsupported();
    classify();
    SbmlModel out;
    out.path = path_;
    out.model.name = m_.isSetId() ? "sbml " + m_.getId() : "sbml model";
    out.model.spec_path = path_;
    out.model.time_unit = "time";
    // Models of chemistry are stiff as a rule (rates over orders of magnitude): BDF.
    out.model.stiffness = Stiffness::kStiff;
    for (const std::string& id : states_) {
      NamedQuantity q;
      q.name = name_[id];
      q.description = description_[id];
      out.model.states.push_back(q);
      out.state_ids.push_back(id);
      out.state_is_species.push_back(m_.getSpecies(id) != nullptr);
    }
    for (const std::string& id : parameters_) {
      Parameter p;
      p.name = name_[id];
      p.description = description_[id];
      p.default_value = value_[id];
      out.model.parameters.push_back(p);
      out.parameter_ids.push_back(id);
    }
    for (const std::string& id : states_) out.model.rhs.push_back({rate_of(id), 0, 0});
    for (const std::string& id : states_) out.initial_values.push_back({initial_value(id), 0, 0});
    for (const auto& [id, kind] : kind_) {
      out.kind[id] = kind;
      out.meaning[id] = kind == EntityKind::kAssignment ? assignment(id) : name_[id];
    }
    for (unsigned r = 0; r < m_.getNumReactions(); ++r) {
      const ::Reaction* reaction = m_.getReaction(r);
      out.kind[reaction->getId()] = EntityKind::kAssignment;
      out.meaning[reaction->getId()] = "(" + kinetic_law(*reaction) + ")";
    }
    return out;
  }

 private:
  [[noreturn]] void refuse(const std::string& what) const {
    throw InputError(path_ + ": " + what +
                     " is not supported (attain reads SBML's species, compartments, parameters, "
                     "reactions, assignment and rate rules, initial assignments and function "
                     "definitions)");
  }

  void refuse_unsupported() {
    if (m_.getNumEvents() > 0) refuse("event " + in_quotes(m_.getEvent(0)->getId()));
    if (m_.getNumConstraints() > 0) refuse("a constraint (the model's first)");
    if (m_.isSetConversionFactor()) refuse("the model's conversion factor " + in_quotes(m_.getConversionFactor()));
    for (unsigned i = 0; i < m_.getNumRules(); ++i) {
      const ::Rule* rule = m_.getRule(i);
      if (rule->isAlgebraic())
        refuse("algebraic rule " + in_quotes(infix(rule->getMath())) + " (the model's rule " + std::to_string(i + 1) +
               ")");
    }
    for (unsigned i = 0; i < m_.getNumSpecies(); ++i) {
      const ::Species* s = m_.getSpecies(i);
      if (s->isSetConversionFactor()) refuse("the conversion factor of species " + in_quotes(s->getId()));
    }
    for (unsigned r = 0; r < m_.getNumReactions(); ++r) {
      const ::Reaction* reaction = m_.getReaction(r);
      if (reaction->isSetFast() && reaction->getFast()) refuse("fast reaction " + in_quotes(reaction->getId()));
      if (!reaction->isSetKineticLaw() || !reaction->getKineticLaw()->isSetMath())
        throw InputError(path_ + ": reaction " + in_quotes(reaction->getId()) + " has no kinetic law");
      const auto check_references = [&](const ::ListOfSpeciesReferences* list) {
        for (unsigned k = 0; k < list->size(); ++k) {
          const auto* reference = static_cast<const ::SpeciesReference*>(list->get(k));
          if (reference->isSetStoichiometryMath())
            refuse("the stoichiometry math of species " + in_quotes(reference->getSpecies()) + " in reaction " +
                   in_quotes(reaction->getId()));
          if (reference->isSetId() &&
              (m_.getRule(reference->getId()) != nullptr || m_.getInitialAssignment(reference->getId()) != nullptr))
            refuse("the variable stoichiometry " + in_quotes(reference->getId()) + " of reaction " +
                   in_quotes(reaction->getId()));
        }
      };
      check_references(reaction->getListOfReactants());
      check_references(reaction->getListOfProducts());
    }
  }

  void name(const std::string& id, const std::string& description) {
    std::string candidate = id;
    while (!is_inline_name(candidate) || taken_.count(candidate) > 0) candidate += "_";
    taken_.insert(candidate);
    name_[id] = candidate;
    description_[id] = description;
  }

  void classify() {
    // SBML ids first, so that a renamed one (a C++ keyword, a grammar function) never takes another's name.
    for (unsigned i = 0; i < m_.getNumSpecies(); ++i) taken_.insert(m_.getSpecies(i)->getId());
    for (unsigned i = 0; i < m_.getNumParameters(); ++i) taken_.insert(m_.getParameter(i)->getId());
    for (unsigned i = 0; i < m_.getNumCompartments(); ++i) taken_.insert(m_.getCompartment(i)->getId());
    std::set<std::string> valid;
    for (const std::string& id : taken_)
      if (is_inline_name(id)) valid.insert(id);
    taken_ = valid;
    const auto rule_of = [&](const std::string& id) { return m_.getRule(id); };
    const auto add_variable = [&](const std::string& id, const std::string& description, bool species) {
      taken_.erase(id);
      name(id, description);
      const ::Rule* rule = rule_of(id);
      if (rule != nullptr && rule->isAssignment()) {
        kind_[id] = EntityKind::kAssignment;
      } else if (species || (rule != nullptr && rule->isRate())) {
        kind_[id] = EntityKind::kState;
        states_.push_back(id);
      } else if (m_.getInitialAssignment(id) != nullptr) {
        // A constant given by an initial assignment: its expression wherever it is used.
        kind_[id] = EntityKind::kAssignment;
      } else {
        kind_[id] = EntityKind::kParameter;
        parameters_.push_back(id);
      }
    };
    for (unsigned i = 0; i < m_.getNumSpecies(); ++i) {
      const ::Species* s = m_.getSpecies(i);
      add_variable(s->getId(), s->getName(), true);
    }
    for (unsigned i = 0; i < m_.getNumCompartments(); ++i) {
      const ::Compartment* c = m_.getCompartment(i);
      add_variable(c->getId(), c->getName(), false);
      value_[c->getId()] = c->isSetSize() ? c->getSize() : (c->getSpatialDimensions() == 0 ? 1.0 : NAN);
    }
    for (unsigned i = 0; i < m_.getNumParameters(); ++i) {
      const ::Parameter* p = m_.getParameter(i);
      add_variable(p->getId(), p->getName(), false);
      value_[p->getId()] = p->isSetValue() ? p->getValue() : NAN;
    }
    // A species in concentration is divided by its compartment's size, which must then be
    // a parameter (constant), not a state or a rule's.
    for (unsigned i = 0; i < m_.getNumSpecies(); ++i) {
      const ::Species* s = m_.getSpecies(i);
      if (s->getHasOnlySubstanceUnits()) continue;
      const std::string& c = s->getCompartment();
      if (kind_.count(c) == 0)
        throw InputError(path_ + ": species " + in_quotes(s->getId()) + " is in compartment " + in_quotes(c) +
                         ", which the model does not define");
      const ::Rule* size_rule = m_.getRule(c);
      if (kind_[c] == EntityKind::kState || size_rule != nullptr)
        refuse("compartment " + in_quotes(c) + " of changing size (a rule or initial assignment) with species " +
               in_quotes(s->getId()) + " in concentration");
    }
  }

  // How a name of the model's math is spelled, in the equations (`initial` false: states
  // are the state variables) or in initial values (states are their initial values).
  std::string resolve(const std::string& id, bool initial, const ::KineticLaw* law = nullptr) {
    if (law != nullptr)
      for (unsigned k = 0; k < law->getNumParameters(); ++k)
        if (law->getParameter(k)->getId() == id) return number_expression(law->getParameter(k)->getValue(), id);
    const auto it = kind_.find(id);
    if (it == kind_.end()) {
      if (const ::Reaction* reaction = m_.getReaction(id)) {
        if (initial) throw InputError("reaction " + in_quotes(id) + " in an initial value");
        return "(" + kinetic_law(*reaction) + ")";
      }
      throw InputError("unknown id " + in_quotes(id));
    }
    switch (it->second) {
      case EntityKind::kState:
        return initial ? "(" + initial_value(id) + ")" : name_[id];
      case EntityKind::kParameter:
        return name_[id];
      case EntityKind::kAssignment:
        return initial ? "(" + initial_assignment_value(id) + ")" : assignment(id);
    }
    return {};
  }

  // Guards the recursion of rules through each other: a cycle is an error, not a stack overflow.
  struct Visit {
    Visit(std::set<std::string>& open, const std::string& id, const std::string& path) : open_(open), id_(id) {
      if (!open_.insert(id).second)
        throw InputError(path + ": the rules or initial assignments of " + in_quotes(id) + " depend on themselves");
    }
    ~Visit() { open_.erase(id_); }
    Visit(const Visit&) = delete;
    Visit& operator=(const Visit&) = delete;
    std::set<std::string>& open_;
    std::string id_;
  };

  // An assignment rule's (or a constant's initial assignment's) expression, parenthesized.
  std::string assignment(const std::string& id) {
    if (const auto it = assignment_text_.find(id); it != assignment_text_.end()) return it->second;
    const Visit visit(open_, id, path_);
    const ::Rule* rule = m_.getRule(id);
    std::string text;
    if (rule != nullptr && rule->isAssignment()) {
      const NameResolver resolver = [&](const std::string& name) { return resolve(name, false); };
      text = "(" + MathWriter(resolver, path_ + ": assignment rule of " + in_quotes(id)).write(rule->getMath()) + ")";
    } else {
      // A constant: its initial assignment is its value throughout.
      text = "(" + initial_assignment_value(id) + ")";
    }
    assignment_text_[id] = text;
    return text;
  }

  // The value at the start of what has an assignment rule or an initial assignment, over the parameters.
  std::string initial_assignment_value(const std::string& id) {
    const Visit visit(open_initial_, id, path_);
    const NameResolver resolver = [&](const std::string& name) { return resolve(name, true); };
    const ::Rule* rule = m_.getRule(id);
    if (rule != nullptr && rule->isAssignment())
      return MathWriter(resolver, path_ + ": assignment rule of " + in_quotes(id)).write(rule->getMath());
    const ::InitialAssignment* assignment = m_.getInitialAssignment(id);
    ATTAIN_ASSERT(assignment != nullptr, "no rule nor initial assignment for " + id);
    return MathWriter(resolver, path_ + ": initial assignment of " + in_quotes(id)).write(assignment->getMath());
  }

  std::string initial_value(const std::string& id) {
    if (const auto it = initial_text_.find(id); it != initial_text_.end()) return it->second;
    const Visit visit(open_initial_, id, path_);
    std::string text;
    if (const ::InitialAssignment* assignment = m_.getInitialAssignment(id)) {
      const NameResolver resolver = [&](const std::string& name) { return resolve(name, true); };
      text = MathWriter(resolver, path_ + ": initial assignment of " + in_quotes(id)).write(assignment->getMath());
    } else if (const ::Species* s = m_.getSpecies(id)) {
      const std::string size = resolve(s->getCompartment(), true);
      if (s->isSetInitialConcentration()) {
        const std::string c = number_expression(s->getInitialConcentration(), path_ + ": species " + in_quotes(id));
        text = s->getHasOnlySubstanceUnits() ? "(" + c + " * " + size + ")" : c;
      } else if (s->isSetInitialAmount()) {
        const std::string a = number_expression(s->getInitialAmount(), path_ + ": species " + in_quotes(id));
        text = s->getHasOnlySubstanceUnits() ? a : "(" + a + " / " + size + ")";
      } else {
        throw InputError(path_ + ": species " + in_quotes(id) + " has no initial amount, concentration or assignment");
      }
    } else {
      const double value = value_.count(id) ? value_[id] : NAN;
      if (std::isnan(value))
        throw InputError(path_ + ": " + in_quotes(id) + " has a rate rule but no initial value or assignment");
      text = number_expression(value, path_ + ": " + in_quotes(id));
    }
    initial_text_[id] = text;
    return text;
  }

  std::string kinetic_law(const ::Reaction& reaction) {
    const ::KineticLaw* law = reaction.getKineticLaw();
    const NameResolver resolver = [&](const std::string& name) { return resolve(name, false, law); };
    return MathWriter(resolver, path_ + ": kinetic law of reaction " + in_quotes(reaction.getId()))
        .write(law->getMath());
  }

  // A state's right-hand side.
  std::string rate_of(const std::string& id) {
    const ::Rule* rule = m_.getRule(id);
    if (rule != nullptr && rule->isRate()) {
      const NameResolver resolver = [&](const std::string& name) { return resolve(name, false); };
      return MathWriter(resolver, path_ + ": rate rule of " + in_quotes(id)).write(rule->getMath());
    }
    const ::Species* s = m_.getSpecies(id);
    ATTAIN_ASSERT(s != nullptr, "a state that is neither a species nor a rate rule's");
    if (s->getBoundaryCondition() || s->getConstant()) return "0";
    std::string sum;
    for (unsigned r = 0; r < m_.getNumReactions(); ++r) {
      const ::Reaction* reaction = m_.getReaction(r);
      double net = 0.0;
      for (unsigned k = 0; k < reaction->getNumReactants(); ++k)
        if (reaction->getReactant(k)->getSpecies() == id)
          net -= reaction->getReactant(k)->isSetStoichiometry() ? reaction->getReactant(k)->getStoichiometry() : 1.0;
      for (unsigned k = 0; k < reaction->getNumProducts(); ++k)
        if (reaction->getProduct(k)->getSpecies() == id)
          net += reaction->getProduct(k)->isSetStoichiometry() ? reaction->getProduct(k)->getStoichiometry() : 1.0;
      if (net == 0.0) continue;
      const std::string rate = "(" + kinetic_law(*reaction) + ")";
      const std::string term = net == 1.0    ? rate
                               : net == -1.0 ? "(-" + rate + ")"
                                             : "(" + number_expression(net, path_) + " * " + rate + ")";
      sum += (sum.empty() ? "" : " + ") + term;
    }
    if (sum.empty()) return "0";
    return s->getHasOnlySubstanceUnits() ? sum : "(" + sum + ") / " + resolve(s->getCompartment(), false);
  }

  std::string path_;
  ::Model& m_;
  std::set<std::string> taken_;
  std::map<std::string, std::string> name_, description_, assignment_text_, initial_text_;
  std::map<std::string, double> value_;
  std::map<std::string, EntityKind> kind_;
  std::vector<std::string> states_, parameters_;
  std::set<std::string> open_, open_initial_;
};

}  // namespace

std::string number_expression(double value, const std::string& where) {
  if (!std::isfinite(value)) throw InputError(where + ": the number " + std::to_string(value) + " is not finite");
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, std::fabs(value));
  ATTAIN_ASSERT(error == std::errc(), "to_chars of a double needs at most 64 characters");
  const std::string digits(buffer, end);
  return value < 0 || std::signbit(value) ? "(-" + digits + ")" : digits;
}

int SbmlModel::state_index(const std::string& id) const {
  for (std::size_t i = 0; i < state_ids.size(); ++i)
    if (state_ids[i] == id) return static_cast<int>(i);
  return -1;
}

int SbmlModel::parameter_index(const std::string& id) const {
  for (std::size_t i = 0; i < parameter_ids.size(); ++i)
    if (parameter_ids[i] == id) return static_cast<int>(i);
  return -1;
}

bool is_inline_name(const std::string& name) {
  try {
    inline_model::Declarations declared;
    declared.parameters = {name};
    inline_model::validate_declarations(declared);
    return true;
  } catch (const inline_model::DeclarationError&) {
    return false;
  }
}

SbmlModel read_sbml(const std::string& path) {
  {
    std::ifstream probe(path);
    if (!probe) throw InputError(path + ": the SBML model cannot be read (no such file, or not readable)");
  }
  ::SBMLReader reader;
  const std::unique_ptr<::SBMLDocument> document(reader.readSBMLFromFile(path));
  if (document == nullptr) throw InputError(path + ": cannot be read as SBML");
  for (unsigned i = 0; i < document->getNumErrors(); ++i) {
    const ::SBMLError* error = document->getError(i);
    if (error->getSeverity() >= ::LIBSBML_SEV_ERROR)
      throw InputError(path + ":" + std::to_string(error->getLine()) + ":" + std::to_string(error->getColumn()) + ": " +
                       error->getShortMessage() + ": " + error->getMessage());
  }
  if (document->getModel() == nullptr) throw InputError(path + ": the SBML document holds no model");
  if (document->getModel()->getNumFunctionDefinitions() > 0) {
    ::ConversionProperties properties;
    properties.addOption("expandFunctionDefinitions", true);
    if (document->convert(properties) != ::LIBSBML_OPERATION_SUCCESS)
      throw InputError(path + ": its function definitions cannot be expanded (" +
                       (document->getNumErrors() > 0 ? document->getError(document->getNumErrors() - 1)->getMessage()
                                                     : std::string("libsbml gives no reason")) +
                       ")");
  }
  return Importer(path, *document->getModel()).run();
}

std::string formula_to_expression(const std::string& formula, const NameResolver& resolve) {
  ::L3ParserSettings settings;
  settings.setParseLog(::L3P_PARSE_LOG_AS_LN);  // PEtab's log is natural (sympy's)
  settings.setParseCollapseMinus(true);
  const std::unique_ptr<ASTNode> math(::SBML_parseL3FormulaWithSettings(formula.c_str(), &settings));
  if (math == nullptr) {
    char* message = ::SBML_getLastParseL3Error();
    std::string why = message != nullptr ? message : "it cannot be parsed";
    std::free(message);  // NOLINT(cppcoreguidelines-no-malloc): libsbml's allocation
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    throw InputError("formula '" + formula + "': " + why);
  }
  const NameResolver with_time = [&](const std::string& id) {
    try {
      return resolve(id);
    } catch (const InputError&) {
      if (id == "time" || id == "t") return std::string("t");
      throw;
    }
  };
  return MathWriter(with_time, "formula '" + formula + "'").write(math.get());
}

}  // namespace attain::petab
