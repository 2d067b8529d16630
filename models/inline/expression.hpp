// Expressions of inline models: the right-hand side of a model written as
// equations in a spec ("x2 = -omega^2*x1 + u"), parsed, checked against the
// declared names and emitted as C++ for the templated rhs of a model struct.
//
// Why hand-written rather than a packaged parser: muParser and exprtk are
// evaluators (they compute doubles at run time; they cannot produce C++ that is
// instantiated with the engine's AD scalar, attain::Jet), and Boost.Spirit would be a new,
// heavy dependency for a grammar of five precedence levels. What is needed here
// is an AST we control (to emit fully parenthesized C++ in the parse's exact
// evaluation order) and errors that name the token and its column: a small
// recursive-descent parser does both in a few hundred lines.
//
// Grammar (one expression; spaces, tabs and newlines between tokens are ignored):
//   sum     := product (('+' | '-') product)*          left-associative
//   product := unary (('*' | '/') unary)*              left-associative
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?                    right-associative, binds
//                                                      tighter than a sign: -x^2 = -(x^2)
//   primary := number | name | function '(' sum (',' sum)* ')' | '(' sum ')'
//   number  := digits ['.' digits*] [exponent] | '.' digits [exponent]
//   exponent:= ('e' | 'E') ['+' | '-'] digits
// Names are the declared states, controls and parameters, and t (time).
// Functions: sin cos tan asin acos atan exp log log10 sqrt abs tanh sinh cosh asinh
// acosh atanh floor ceil (one argument); pow atan2 min max (two). Conditions, as numbers
// (1 true, 0 false, of no derivative): lt le gt ge eq ne (two), and or xor (one or
// more), not (one); piecewise(v1, c1, v2, c2, ..., [otherwise]) is the value of the
// first condition that is not 0 (SBML's piecewise; NaN when none holds and no
// otherwise is given).
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "engine/errors.hpp"

namespace attain::inline_model {

// Deeper nesting (parentheses, signs, exponents, call arguments) is an error:
// the parser recurses once per level, and a spec must not overflow its stack.
inline constexpr int kMaxNesting = 200;
// Taller trees (a+b+c+... is ((a+b)+c)+..., one level per operator) are an error:
// everything that walks the tree (emission, destruction) recurses once per level.
inline constexpr int kMaxHeight = 1000;
// An inline model's size, bounded before it is compiled (the compile of its C++
// takes about 12 ms per operation at -O3, and grows with the states).
inline constexpr int kMaxInlineStates = 1000;
inline constexpr long kMaxInlineOperations = 10000;
// x^k with a literal integer 0 <= k <= kMaxIntegerPower is emitted as repeated
// multiplication; other exponents call pow.
inline constexpr int kMaxIntegerPower = 16;

// A bad expression. what() is the whole message, e.g.
//   unknown name 'omgea' at column 7 (declared: x1, x2, u, a, b, t)
// column: 0-based byte offset in the expression text; token: the offending text
// as written ("" when the expression ended too early).
class ExpressionError : public InputError {
 public:
  ExpressionError(const std::string& message, int column, std::string token)
      : InputError(message), column_(column), token_(std::move(token)) {}
  [[nodiscard]] int column() const noexcept { return column_; }
  [[nodiscard]] const std::string& token() const noexcept { return token_; }

 private:
  int column_;
  std::string token_;
};

// A bad declared name (not an identifier, a C++ keyword, reserved, or declared twice).
class DeclarationError : public InputError {
 public:
  DeclarationError(const std::string& message, std::string name) : InputError(message), name_(std::move(name)) {}
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
};

struct Node {
  enum class Kind {
    kNumber,  // value; text is the literal as written
    kName,    // text is the name
    kNegate,  // -args[0]
    kPlus,    // +args[0]
    kBinary,  // args[0] text args[1]; text is "+", "-", "*", "/" or "^"
    kCall,    // text(args...); text is the function
  };
  Kind kind = Kind::kNumber;
  std::string text;
  double value = 0.0;
  int column = 0;  // of the token that made the node (the operator, name, number, function)
  int height = 1;  // 1 + the tallest child's
  std::vector<Node> args;
};

// The nodes of the tree under `node` (itself included): its numbers, names and operations.
[[nodiscard]] long count_nodes(const Node& node);

struct ParsedExpression {
  Node root;
  std::vector<std::string> names_used;  // each once, in order of first use; may include "t"
  [[nodiscard]] bool uses(std::string_view name) const;
  [[nodiscard]] bool uses_time() const { return uses("t"); }
};

// The names an inline model declares, in the order of its state, control and
// parameter vectors.
struct Declarations {
  std::vector<std::string> states;
  std::vector<std::string> controls;
  std::vector<std::string> parameters;
  // states, then controls, then parameters.
  [[nodiscard]] std::vector<std::string> all() const;
};

// Throws DeclarationError unless every name matches [A-Za-z_][A-Za-z0-9_]*, is
// no C++ keyword, not t (time) nor a function's name, and is declared once across
// states, controls and parameters.
void validate_declarations(const Declarations& declared);

// Throws ExpressionError (see the grammar above). The declarations are assumed
// valid (validate_declarations).
[[nodiscard]] ParsedExpression parse_expression(std::string_view text, const Declarations& declared);

// How each name is spelled in C++ (x1 -> "x[0]", t -> "t").
using CppNames = std::map<std::string, std::string, std::less<>>;
// x[i] for the states, u[i] for the controls, p[i] for the parameters, t for t:
// the arguments of a model's rhs.
[[nodiscard]] CppNames rhs_argument_names(const Declarations& declared);

// Fully parenthesized C++ evaluating the nodes in the parse's order. A name
// missing from `names` is a bug of the caller (InternalError).
[[nodiscard]] std::string emit_cpp(const Node& node, const CppNames& names);

// A double as a C++ double literal that reads back to the same bits: the
// shortest round-trip form, with ".0" added when it would otherwise be an
// integer literal ("2" -> "2.0", 1e-3 -> "0.001", 1e300 -> "1e+300"); infinities
// and NaN as std::numeric_limits<double> expressions (the source must include <limits>).
[[nodiscard]] std::string double_literal(double value);

}  // namespace attain::inline_model
