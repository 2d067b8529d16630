// An inline model (equations written in a spec) turned into the C++ source of
// a model struct, as in models/*.hpp, ending with ATTAIN_MODEL(<struct>): the
// source `attain build-model` compiles into a plugin (models/plugin.hpp).
// Nothing here touches files or compilers.
#pragma once

#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "engine/model/model_info.hpp"

namespace attain::inline_model {

// One state's right-hand side, with where it was written: the generated code
// carries `#line <line> "<spec path>"`, so that a compiler's message about it
// points at the spec.
struct Equation {
  std::string expression;
  int line = 0;    // 1-based line in the spec; 0: unknown (no #line)
  int column = 0;  // 0-based column of the expression's first character on that line
};

struct InlineModel {
  std::string name;       // ModelInfo::name; the struct's name is derived from it
  std::string spec_path;  // for the summary, #line and messages
  std::string time_unit = "s";
  Stiffness stiffness = Stiffness::kUnknown;  // `stiff = true | false` in the spec
  std::vector<NamedQuantity> states;
  std::vector<Control> controls;      // with default bounds
  std::vector<Parameter> parameters;  // with default values
  std::vector<Equation> rhs;          // one per state, in the states' order
};

// A bad expression of an inline model, located in the spec. what() is, e.g.
//   spec.toml:14:22: equation of state 'x2': unknown name 'omgea' at column 7 (declared: x1, x2, u, a, b, t)
// where 14:22 is the 1-based line and column in the spec and "column 7" the
// 0-based offset in the expression.
class InlineModelError : public InputError {
 public:
  InlineModelError(const std::string& message, std::string path, int line, int column)
      : InputError(message), path_(std::move(path)), line_(line), column_(column) {}
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] int line() const noexcept { return line_; }      // 1-based; 0 when unknown
  [[nodiscard]] int column() const noexcept { return column_; }  // 0-based, in the spec line

 private:
  std::string path_;
  int line_;
  int column_;
};

// "Inline" + the model's name in CamelCase, letters and digits only:
// "damped pendulum-2" -> "InlineDampedPendulum2"; "InlineModel" when nothing is left.
// The prefix keeps it clear of C++ keywords, of Eigen and of the rhs's T and P.
[[nodiscard]] std::string struct_name(const std::string& model_name);

// A C++ string literal (with its quotes) holding exactly `text`: backslash and
// quote escaped, every byte outside printable ASCII as a three-digit octal escape.
[[nodiscard]] std::string string_literal(const std::string& text);

// The complete source file. Throws DeclarationError for a bad name (see
// validate_declarations), InlineModelError for a bad expression or an equation
// count that is not the number of states, InputError when there is no state.
[[nodiscard]] std::string generate_model_source(const InlineModel& model);

}  // namespace attain::inline_model
