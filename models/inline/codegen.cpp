// Source generation for inline models (see codegen.hpp). The generated file is
// laid out as a hand-written model header: sizes, info(), a templated rhs with
// one `dx[i] = ...;` per state, then the plugin's ATTAIN_MODEL line.
#include "models/inline/codegen.hpp"

#include <algorithm>

#include <cctype>
#include <cstdio>
#include <sstream>

#include "models/inline/expression.hpp"

namespace attain::inline_model {

namespace {

Declarations declarations_of(const InlineModel& model) {
  Declarations declared;
  for (const NamedQuantity& state : model.states) declared.states.push_back(state.name);
  for (const Control& control : model.controls) declared.controls.push_back(control.name);
  for (const Parameter& parameter : model.parameters) declared.parameters.push_back(parameter.name);
  return declared;
}

// Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) about "{" + std::string.
std::string quantity(const NamedQuantity& q) {
  std::string text = "{";
  text += string_literal(q.name);
  text += ", ";
  text += string_literal(q.unit);
  text += ", ";
  text += string_literal(q.description);
  text += "}";
  return text;
}

std::string zeros(std::size_t count) {
  std::string list = "{";
  for (std::size_t i = 0; i < count; ++i) list += (i ? ", 0.0" : "0.0");
  return list + "}";
}

// "path:line:column: " (1-based, as compilers print), or "path: " without a line.
std::string location(const std::string& path, int line, int column) {
  if (line <= 0) return path + ": ";
  return path + ":" + std::to_string(line) + ":" + std::to_string(column + 1) + ": ";
}

}  // namespace

std::string struct_name(const std::string& model_name) {
  std::string name = "Inline";
  bool word_start = true;
  for (const char c : model_name) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x80 && std::isalnum(byte)) {
      name += word_start ? static_cast<char>(std::toupper(byte)) : c;
      word_start = false;
    } else {
      word_start = true;
    }
  }
  return name == "Inline" ? "InlineModel" : name;
}

std::string string_literal(const std::string& text) {
  std::string literal = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      literal += '\\';
      literal += c;
    } else if (byte >= 0x20 && byte < 0x7f) {
      literal += c;
    } else {
      // Octal takes at most three digits, so a digit that follows stays itself
      // (a \x escape would swallow it); bytes, so no source charset is involved.
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\%03o", byte);
      literal += escaped;
    }
  }
  return literal + "\"";
}

std::string generate_model_source(const InlineModel& model) {
  const Declarations declared = declarations_of(model);
  validate_declarations(declared);
  if (model.states.empty())
    throw InputError(location(model.spec_path, 0, 0) + "inline model '" + model.name + "' declares no state");
  if (model.rhs.size() != model.states.size())
    throw InlineModelError(location(model.spec_path, 0, 0) + "inline model '" + model.name + "' has " +
                               std::to_string(model.states.size()) + " states but " + std::to_string(model.rhs.size()) +
                               " equations",
                           model.spec_path, 0, 0);

  // Bounded before anything is compiled: the compile of the generated C++ (its AD
  // Jacobians at -O3) takes about 12 ms per operation and grows with the states, and a
  // 10⁴-state or 600 kB model would keep the compiler busy for many minutes.
  if (model.states.size() > static_cast<std::size_t>(kMaxInlineStates))
    throw InputError(location(model.spec_path, 0, 0) + "[model] states: inline model '" + model.name + "' declares " +
                     std::to_string(model.states.size()) + " states: at most " + std::to_string(kMaxInlineStates) +
                     " (its compile would take many minutes)");
  const CppNames names = rhs_argument_names(declared);
  std::vector<std::string> right_hand_sides;
  bool uses_time = false;
  long operations = 0;
  for (std::size_t i = 0; i < model.rhs.size(); ++i) {
    const Equation& equation = model.rhs[i];
    try {
      const ParsedExpression parsed = parse_expression(equation.expression, declared);
      operations += count_nodes(parsed.root);
      if (operations > kMaxInlineOperations)
        throw InlineModelError(location(model.spec_path, equation.line, equation.column) + "inline model '" +
                                   model.name + "': its equations up to that of state '" + model.states[i].name +
                                   "' have " + std::to_string(operations) + " operations: at most " +
                                   std::to_string(kMaxInlineOperations) +
                                   " (its compile takes about 12 ms per operation)",
                               model.spec_path, equation.line, equation.column);
      uses_time = uses_time || parsed.uses_time();
      right_hand_sides.push_back(emit_cpp(parsed.root, names));
    } catch (const ExpressionError& error) {
      const int column = equation.column + error.column();
      throw InlineModelError(location(model.spec_path, equation.line, column) + "equation of state '" +
                                 model.states[i].name + "': " + error.what(),
                             model.spec_path, equation.line, column);
    }
  }

  const std::string type = struct_name(model.name);
  std::ostringstream out;
  out << "// Generated by attain from an inline model in a spec: edit the spec, not this file.\n"
         "#include <cmath>\n"
         "#include <limits>\n"
         "\n"
         "#include \"models/plugin.hpp\"\n"
         "#include \"models/inline/functions.hpp\"\n"
         "\n"
      << "struct " << type << " {\n"
      << "  static constexpr int kStates = " << model.states.size() << ";\n"
      << "  static constexpr int kControls = " << model.controls.size() << ";\n"
      << "  static constexpr int kParameters = " << model.parameters.size() << ";\n"
      << "  static constexpr bool kAutonomous = " << (uses_time ? "false" : "true") << ";\n"
      << "\n"
      << "  static ::attain::ModelInfo info() {\n"
      << "    ::attain::ModelInfo i;\n"
      << "    i.name = " << string_literal(model.name) << ";\n"
      << "    i.summary = " << string_literal("inline model from " + model.spec_path) << ";\n"
      << "    i.time_unit = " << string_literal(model.time_unit) << ";\n";
  if (model.stiffness != Stiffness::kUnknown)
    out << "    i.stiffness = ::attain::Stiffness::" << (model.stiffness == Stiffness::kStiff ? "kStiff" : "kNonStiff")
        << ";\n";
  out << "    i.states = {\n";
  for (const NamedQuantity& state : model.states) out << "        " << quantity(state) << ",\n";
  out << "    };\n";
  if (!model.controls.empty()) {
    out << "    i.controls = {\n";
    for (const Control& control : model.controls)
      out << "        {" << quantity(control) << ", " << double_literal(control.lower) << ", "
          << double_literal(control.upper) << "},\n";
    out << "    };\n";
  }
  if (!model.parameters.empty()) {
    out << "    i.parameters = {\n";
    for (const Parameter& parameter : model.parameters)
      out << "        {" << quantity(parameter) << ", " << double_literal(parameter.default_value) << "},\n";
    out << "    };\n";
  }
  out << "    i.example = {" << zeros(model.states.size()) << ", " << zeros(model.states.size())
      << ", 1.0, \"none given: from the zero state to the zero state, tau = 1\"};\n"
      << "    return i;\n"
      << "  }\n"
      << "\n"
      << "  template <class T, class P>\n"
      << "  static void rhs([[maybe_unused]] const T& t, [[maybe_unused]] const T* x, [[maybe_unused]] const T* u,\n"
      << "                  [[maybe_unused]] const P* p, T* dx) {\n"
      << "    // For Jets, argument-dependent lookup finds attain's Jet overloads instead.\n"
      << "    using std::sin, std::cos, std::tan, std::asin, std::acos, std::exp, std::log, std::sqrt, std::abs,\n"
      << "        std::tanh, std::sinh, std::cosh, std::log10, std::asinh, std::acosh, std::atanh;\n";
  for (std::size_t i = 0; i < right_hand_sides.size(); ++i) {
    const Equation& equation = model.rhs[i];
    if (equation.line > 0) out << "#line " << equation.line << " " << string_literal(model.spec_path) << "\n";
    out << "    dx[" << i << "] = " << right_hand_sides[i] << ";\n";
  }
  // Back to the generated file for what follows, so that a message about it (an
  // instantiation note at ATTAIN_MODEL) does not point into the spec.
  if (!model.rhs.empty() && model.rhs.back().line > 0) {
    const std::string so_far = out.str();
    out << "#line " << std::count(so_far.begin(), so_far.end(), '\n') + 2 << " \"<generated model code>\"\n";
  }
  out << "  }\n"
      << "};\n"
      << "\n"
      << "ATTAIN_MODEL(" << type << ")\n";
  return out.str();
}

}  // namespace attain::inline_model
