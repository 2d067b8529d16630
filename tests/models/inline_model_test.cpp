// Inline models: the expression parser (precedence, every rejection with its
// column and token, limits), the C++ it emits (order of evaluation, literals,
// powers), the generated source, and the helpers that source calls.
#include <gtest/gtest.h>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "models/cylindrical_robot.hpp"
#include "models/inline/codegen.hpp"
#include "models/inline/expression.hpp"
#include "models/inline/functions.hpp"

namespace attain::inline_model {
namespace {

// x1, x2 -> x[0], x[1]; u -> u[0]; a, b -> p[0], p[1].
const Declarations kDeclared{{"x1", "x2"}, {"u"}, {"a", "b"}};

std::string emit(const std::string& text) {
  return emit_cpp(parse_expression(text, kDeclared).root, rhs_argument_names(kDeclared));
}

TEST(InlineExpression, PrecedenceAndAssociativity) {
  EXPECT_EQ(emit("a*b*x1"), "((p[0] * p[1]) * x[0])");
  EXPECT_EQ(emit("a - b - x1"), "((p[0] - p[1]) - x[0])");
  EXPECT_EQ(emit("a / b / x1"), "((p[0] / p[1]) / x[0])");
  EXPECT_EQ(emit("a / b * x1"), "((p[0] / p[1]) * x[0])");
  EXPECT_EQ(emit("a + b * x1"), "(p[0] + (p[1] * x[0]))");
  EXPECT_EQ(emit("a * b + x1"), "((p[0] * p[1]) + x[0])");
  EXPECT_EQ(emit("(a + b) * x1"), "((p[0] + p[1]) * x[0])");
  EXPECT_EQ(emit("a - (b - x1)"), "(p[0] - (p[1] - x[0]))");
  // ^ binds tighter than a sign, and to the right.
  EXPECT_EQ(emit("-x1^2"), "(-(::attain::inline_model::ipow<2>(x[0])))");
  EXPECT_EQ(emit("(-x1)^2"), "::attain::inline_model::ipow<2>((-(x[0])))");
  EXPECT_EQ(emit("a^b^x1"), "::attain::inline_model::pow(p[0], ::attain::inline_model::pow(p[1], x[0]))");
  EXPECT_EQ(emit("2^-x1"), "::attain::inline_model::pow(2.0, (-(x[0])))");
  EXPECT_EQ(emit("a*x1^2"), "(p[0] * ::attain::inline_model::ipow<2>(x[0]))");
  // A sign binds tighter than * and /.
  EXPECT_EQ(emit("-a*b"), "((-(p[0])) * p[1])");
  EXPECT_EQ(emit("a - -b"), "(p[0] - (-(p[1])))");
  EXPECT_EQ(emit("--a"), "(-((-(p[0]))))");
  EXPECT_EQ(emit("+a"), "p[0]");
  EXPECT_EQ(emit("a * +b"), "(p[0] * p[1])");
  // Functions: std ones unqualified (found by ADL for Jets), the rest through functions.hpp.
  EXPECT_EQ(emit("sin(x1) + atan2(x2, t)"), "(sin(x[0]) + ::attain::inline_model::atan2(x[1], t))");
  EXPECT_EQ(emit("min(a, max(b, u))"), "::attain::inline_model::min(p[0], ::attain::inline_model::max(p[1], u[0]))");
  EXPECT_EQ(emit("pow(x1, 2)"), "::attain::inline_model::pow(x[0], 2.0)");
  EXPECT_EQ(emit("sqrt(abs(x1 - a))"), "sqrt(abs((x[0] - p[0])))");
  EXPECT_EQ(emit(" exp ( log ( x1 ) ) "), "exp(log(x[0]))");
  EXPECT_EQ(emit("tan(asin(acos(atan(tanh(sinh(cosh(x1)))))))"),
            "tan(asin(acos(::attain::inline_model::atan(tanh(sinh(cosh(x[0])))))))");
  // Whitespace of any kind between tokens.
  EXPECT_EQ(emit("a\t*\n b\r\n"), "(p[0] * p[1])");
}

TEST(InlineExpression, IntegerPowersBecomeMultiplications) {
  EXPECT_EQ(emit("x1^0"), "::attain::inline_model::ipow<0>(x[0])");
  EXPECT_EQ(emit("x1^1"), "::attain::inline_model::ipow<1>(x[0])");
  EXPECT_EQ(emit("x1^16"), "::attain::inline_model::ipow<16>(x[0])");
  EXPECT_EQ(emit("x1^007"), "::attain::inline_model::ipow<7>(x[0])");
  EXPECT_EQ(emit("(x1 + a)^3"), "::attain::inline_model::ipow<3>((x[0] + p[0]))");
  // Only literal integers up to 16, as written: anything else is pow.
  EXPECT_EQ(emit("x1^17"), "::attain::inline_model::pow(x[0], 17.0)");
  EXPECT_EQ(emit("x1^2.0"), "::attain::inline_model::pow(x[0], 2.0)");
  EXPECT_EQ(emit("x1^2e0"), "::attain::inline_model::pow(x[0], 2.0)");
  EXPECT_EQ(emit("x1^-2"), "::attain::inline_model::pow(x[0], (-(2.0)))");
  EXPECT_EQ(emit("x1^(2)"), "::attain::inline_model::ipow<2>(x[0])");  // parentheses make no node
  EXPECT_EQ(emit("x1^a"), "::attain::inline_model::pow(x[0], p[0])");
}

TEST(InlineExpression, NamesUsed) {
  const ParsedExpression parsed = parse_expression("b*x1 + x1*t - sin(b)", kDeclared);
  EXPECT_EQ(parsed.names_used, (std::vector<std::string>{"b", "x1", "t"}));
  EXPECT_TRUE(parsed.uses_time());
  EXPECT_TRUE(parsed.uses("x1"));
  EXPECT_FALSE(parsed.uses("u"));
  EXPECT_FALSE(parse_expression("x1 + u", kDeclared).uses_time());
}

struct Rejection {
  std::string expression;
  int column;
  std::string token;
  std::string message;  // what() exactly
};

TEST(InlineExpression, RejectionsNameTheTokenAndColumn) {
  const std::string functions =
      "sin, cos, tan, asin, acos, atan, exp, log, log10, sqrt, abs, tanh, sinh, cosh, asinh, acosh, atanh, floor, "
      "ceil, pow, atan2, min, max, lt, le, gt, ge, eq, ne, and, or, xor, not, piecewise";
  const std::vector<Rejection> rejections = {
      {"a*x1 + omgea", 7, "omgea", "unknown name 'omgea' at column 7 (declared: x1, x2, u, a, b, t)"},
      {"X1", 0, "X1", "unknown name 'X1' at column 0 (declared: x1, x2, u, a, b, t)"},
      {"foo(x1)", 0, "foo", "unknown function 'foo' at column 0 (functions: " + functions + ")"},
      {"x1(2)", 0, "x1", "unknown function 'x1' at column 0 (functions: " + functions + ")"},
      {"2*sin(x1, x2)", 2, "sin", "function 'sin' at column 2 takes 1 argument, not 2"},
      {"pow(x1)", 0, "pow", "function 'pow' at column 0 takes 2 arguments, not 1"},
      {"atan2(1, 2, 3)", 0, "atan2", "function 'atan2' at column 0 takes 2 arguments, not 3"},
      {"sin + 1", 0, "sin", "function 'sin' at column 0 needs its arguments in parentheses"},
      {"x1;", 2, ";", "unexpected character ';' at column 2"},
      {"{x1}", 0, "{", "unexpected character '{' at column 0"},
      {"x1 + \"a\"", 5, "\"", "unexpected character '\"' at column 5"},
      {"x1 # note", 3, "#", "unexpected character '#' at column 3"},
      {"x1 \\ 2", 3, "\\", "unexpected character '\\' at column 3"},
      {"x1 = 2", 3, "=", "unexpected character '=' at column 3"},
      {"x1 % 2", 3, "%", "unexpected character '%' at column 3"},
      {"x1 \xce\xb8", 3, "\xce\xb8", "unexpected character '\xce\xb8' at column 3"},  // θ
      {"x1\x01", 2, "\\x01", "unexpected character '\\x01' at column 2"},
      {"", 0, "", "empty expression"},
      {" \t ", 0, "", "empty expression"},
      {"(x1 + 2", 0, "(", "unbalanced parenthesis: '(' at column 0 is not closed"},
      {"sin(x1", 3, "(", "unbalanced parenthesis: '(' at column 3 is not closed"},
      {"x1 + 2)", 6, ")", "unbalanced parenthesis: ')' at column 6 has no matching '('"},
      {"(x1 x2)", 4, "x2", "unexpected 'x2' at column 4 (expected an operator or ')')"},
      {"x1 x2", 3, "x2", "unexpected 'x2' at column 3 (expected an operator)"},
      {"2x1", 1, "x1", "unexpected 'x1' at column 1 (expected an operator)"},
      {"x1 +", 4, "", "expected a number, a name or '(' but the expression ends at column 4"},
      {"*x1", 0, "*", "expected a number, a name or '(' but found '*' at column 0"},
      {"x1 ^ ^ 2", 5, "^", "expected a number, a name or '(' but found '^' at column 5"},
      {"()", 1, ")", "expected a number, a name or '(' but found ')' at column 1"},
      {"pow(x1,)", 7, ")", "expected a number, a name or '(' but found ')' at column 7"},
      {"min(, x1)", 4, ",", "expected a number, a name or '(' but found ',' at column 4"},
      {"1e400", 0, "1e400", "number '1e400' at column 0 is out of the range of a double"},
      {"a + 1e-400", 4, "1e-400", "number '1e-400' at column 4 is out of the range of a double"},
      {"1e+ 2", 0, "1e+", "malformed number '1e+' at column 0 (the exponent needs digits, as in 1e-3)"},
      {"x1*2ex", 3, "2ex", "malformed number '2ex' at column 3 (the exponent needs digits, as in 1e-3)"},
  };
  for (const Rejection& r : rejections) {
    SCOPED_TRACE("expression: " + r.expression);
    try {
      (void)parse_expression(r.expression, kDeclared);
      ADD_FAILURE() << "accepted";
    } catch (const ExpressionError& error) {
      EXPECT_EQ(error.column(), r.column);
      EXPECT_EQ(error.token(), r.token);
      EXPECT_EQ(std::string(error.what()), r.message);
    }
  }
}

TEST(InlineExpression, ErrorsAreInputErrors) { EXPECT_THROW((void)parse_expression("x1 +", kDeclared), InputError); }

int rejected_column(const std::string& text) {
  try {
    (void)parse_expression(text, kDeclared);
  } catch (const ExpressionError& error) {
    return error.column();
  }
  return -1;
}

TEST(InlineExpression, NestingIsLimited) {
  const auto nested = [](int levels, const std::string& open, const std::string& close) {
    std::string text;
    for (int k = 0; k < levels; ++k) text += open;
    text += "x1";
    for (int k = 0; k < levels; ++k) text += close;
    return text;
  };
  EXPECT_NO_THROW((void)parse_expression(nested(kMaxNesting, "(", ")"), kDeclared));
  EXPECT_EQ(rejected_column(nested(kMaxNesting + 1, "(", ")")), kMaxNesting);
  EXPECT_NO_THROW((void)parse_expression(nested(kMaxNesting, "-", ""), kDeclared));
  EXPECT_EQ(rejected_column(nested(kMaxNesting + 1, "-", "")), kMaxNesting);
  EXPECT_EQ(rejected_column(nested(kMaxNesting + 1, "sin(", ")")), 4 * kMaxNesting + 3);
  // Exponents: x1^x1^...^x1, each ^ one level.
  std::string tower = "x1";
  for (int k = 0; k <= kMaxNesting; ++k) tower += "^x1";
  EXPECT_EQ(rejected_column(tower), 2 + 3 * kMaxNesting);
  try {
    (void)parse_expression(nested(kMaxNesting + 1, "(", ")"), kDeclared);
  } catch (const ExpressionError& error) {
    EXPECT_EQ(error.token(), "(");
    EXPECT_EQ(std::string(error.what()),
              "expression nested deeper than 200 levels (parentheses, signs, exponents, calls) at column 200");
  }
  // Far beyond the limit: an error, not a stack overflow.
  EXPECT_EQ(rejected_column(nested(100000, "(", ")")), kMaxNesting);
  EXPECT_EQ(rejected_column(std::string(100000, '-') + "x1"), kMaxNesting);
}

TEST(InlineExpression, ChainsAreLimited) {
  // x1 + x1 + ... is ((x1 + x1) + x1) + ...: one tree level per operator.
  const auto chain = [](int operators) {
    std::string text = "x1";
    for (int k = 0; k < operators; ++k) text += " + x1";
    return text;
  };
  const ParsedExpression longest = parse_expression(chain(kMaxHeight - 1), kDeclared);
  EXPECT_EQ(longest.root.height, kMaxHeight);
  // The kMaxHeight-th '+' (1-based k) is at column 5k - 2.
  EXPECT_EQ(rejected_column(chain(kMaxHeight)), 5 * kMaxHeight - 2);
  EXPECT_EQ(rejected_column(chain(100000)), 5 * kMaxHeight - 2);
}

double read_back(const std::string& literal) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(literal.data(), literal.data() + literal.size(), value);
  EXPECT_EQ(error, std::errc()) << literal;
  EXPECT_EQ(end, literal.data() + literal.size()) << literal;
  return value;
}

TEST(InlineExpression, NumbersAreDoubleLiteralsThatRoundTrip) {
  EXPECT_EQ(emit("2"), "2.0");
  EXPECT_EQ(emit("100"), "100.0");
  EXPECT_EQ(emit("0"), "0.0");
  EXPECT_EQ(emit("1e-3"), "0.001");
  EXPECT_EQ(emit("1.5E2"), "150.0");
  EXPECT_EQ(emit(".5"), "0.5");
  EXPECT_EQ(emit("3."), "3.0");
  EXPECT_EQ(emit("1e22"), "1e+22");
  EXPECT_EQ(emit("0.1"), "0.1");
  EXPECT_EQ(emit("0.30000000000000004"), "0.30000000000000004");
  EXPECT_EQ(emit("3.14159265358979323846264338327950288"), "3.141592653589793");
  EXPECT_EQ(emit("123456789012345678901234567890"), "1.2345678901234568e+29");
  EXPECT_EQ(emit("1.7976931348623157e308"), "1.7976931348623157e+308");
  EXPECT_EQ(emit("2.2250738585072014e-308"), "2.2250738585072014e-308");
  EXPECT_EQ(double_literal(-15.0), "-15.0");
  EXPECT_EQ(double_literal(INFINITY), "::std::numeric_limits<double>::infinity()");
  EXPECT_EQ(double_literal(-INFINITY), "(-::std::numeric_limits<double>::infinity())");

  // Random finite non-negative doubles: written shortest, parsed, emitted, read back bit for bit.
  std::mt19937_64 random(20240611);
  for (int k = 0; k < 20000; ++k) {
    const double value = std::abs(std::bit_cast<double>(random()));
    if (!std::isfinite(value) || value < 1e-300) continue;  // from_chars calls tiny values out of range
    char text[64];
    const auto [end, error] = std::to_chars(text, text + sizeof text, value);
    ASSERT_EQ(error, std::errc());
    const std::string literal = emit(std::string(text, end));
    ASSERT_NE(literal.find_first_of(".e"), std::string::npos) << literal;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(read_back(literal)), std::bit_cast<std::uint64_t>(value)) << literal;
  }
}

std::string declaration_error(const Declarations& declared) {
  try {
    validate_declarations(declared);
  } catch (const DeclarationError& error) {
    return error.what();
  }
  return "";
}

TEST(InlineDeclarations, NamesAreUniqueIdentifiers) {
  EXPECT_EQ(declaration_error(kDeclared), "");
  EXPECT_EQ(declaration_error({{"d", "d_dot", "theta", "_x9"}, {"F", "T"}, {"m_k", "M_z"}}), "");
  const std::string not_identifier = "' is not an identifier (letters, digits and '_', not starting with a digit)";
  EXPECT_EQ(declaration_error({{"x 1"}, {}, {}}), "state name 'x 1" + not_identifier);
  EXPECT_EQ(declaration_error({{"1x"}, {}, {}}), "state name '1x" + not_identifier);
  EXPECT_EQ(declaration_error({{""}, {}, {}}), "state name '" + not_identifier);
  EXPECT_EQ(declaration_error({{"a-b"}, {}, {}}), "state name 'a-b" + not_identifier);
  EXPECT_EQ(declaration_error({{"x1"}, {"\xce\xb8"}, {}}), "control name '\xce\xb8" + not_identifier);
  EXPECT_EQ(declaration_error({{"x1"}, {"a\xff"}, {}}), "control name 'a\\xff" + not_identifier);
  EXPECT_EQ(declaration_error({{"x1"}, {}, {"a\"b"}}), "parameter name 'a\"b" + not_identifier);
  EXPECT_EQ(declaration_error({{"x1"}, {}, {"a\nb"}}), "parameter name 'a\\x0ab" + not_identifier);
  EXPECT_EQ(declaration_error({{"class"}, {}, {}}), "state name 'class' is a C++ keyword");
  EXPECT_EQ(declaration_error({{"x1"}, {"and"}, {}}), "control name 'and' is a C++ keyword");
  EXPECT_EQ(declaration_error({{"x1"}, {}, {"t"}}), "parameter name 't' is reserved (t is time)");
  // The rhs's argument names are free: declared names are emitted as x[i], u[i], p[i].
  EXPECT_EQ(declaration_error({{"x", "dx"}, {"u"}, {"p"}}), "");
  EXPECT_EQ(emit_cpp(parse_expression("x + dx*u - p", {{"x", "dx"}, {"u"}, {"p"}}).root,
                     rhs_argument_names({{"x", "dx"}, {"u"}, {"p"}})),
            "((x[0] + (x[1] * u[0])) - p[0])");
  EXPECT_EQ(declaration_error({{"sin"}, {}, {}}), "state name 'sin' is the name of a function");
  EXPECT_EQ(declaration_error({{"x1", "x1"}, {}, {}}), "state name 'x1' is already declared as a state");
  EXPECT_EQ(declaration_error({{"x1"}, {"F"}, {"F"}}), "parameter name 'F' is already declared as a control");
  try {
    validate_declarations({{"x1"}, {}, {"for"}});
  } catch (const DeclarationError& error) {
    EXPECT_EQ(error.name(), "for");
  }
}

TEST(InlineCodegen, StringLiteralsAndStructNames) {
  EXPECT_EQ(string_literal("kg m^2"), "\"kg m^2\"");
  EXPECT_EQ(string_literal("a\"b\\c\nd"), "\"a\\\"b\\\\c\\012d\"");
  EXPECT_EQ(string_literal("m\xc2\xb2"), "\"m\\302\\262\"");  // m² byte for byte
  EXPECT_EQ(string_literal("\t1"), "\"\\0111\"");             // octal stops after three digits
  EXPECT_EQ(string_literal(""), "\"\"");
  EXPECT_EQ(struct_name("damped pendulum-2"), "InlineDampedPendulum2");
  EXPECT_EQ(struct_name("cylindrical_robot"), "InlineCylindricalRobot");
  EXPECT_EQ(struct_name("2link"), "Inline2link");
  EXPECT_EQ(struct_name("\xce\xb8-model"), "InlineModel");
  EXPECT_EQ(struct_name(""), "InlineModel");
  EXPECT_EQ(struct_name("--"), "InlineModel");
}

InlineModel oscillator() {
  InlineModel m;
  m.name = "forced oscillator";
  m.spec_path = "specs/forced.toml";
  m.states = {{"x1", "1", "position"}, {"x2", "1", "velocity"}};
  m.controls = {{{"u", "1", "force"}, -1.0, 1.0}};
  m.parameters = {{{"omega", "rad/s", "natural frequency"}, 1.0}, {{"eps", "1", "forcing"}, 0.25}};
  m.rhs = {{"x2", 12, 8}, {"-omega^2*x1 + u + eps*sin(t)", 13, 8}};
  return m;
}

TEST(InlineCodegen, GeneratesTheWholeSource) {
  const std::string expected = R"(// Generated by attain from an inline model in a spec: edit the spec, not this file.
#include <cmath>
#include <limits>

#include "models/plugin.hpp"
#include "models/inline/functions.hpp"

struct InlineForcedOscillator {
  static constexpr int kStates = 2;
  static constexpr int kControls = 1;
  static constexpr int kParameters = 2;
  static constexpr bool kAutonomous = false;

  static ::attain::ModelInfo info() {
    ::attain::ModelInfo i;
    i.name = "forced oscillator";
    i.summary = "inline model from specs/forced.toml";
    i.time_unit = "s";
    i.states = {
        {"x1", "1", "position"},
        {"x2", "1", "velocity"},
    };
    i.controls = {
        {{"u", "1", "force"}, -1.0, 1.0},
    };
    i.parameters = {
        {{"omega", "rad/s", "natural frequency"}, 1.0},
        {{"eps", "1", "forcing"}, 0.25},
    };
    i.example = {{0.0, 0.0}, {0.0, 0.0}, 1.0, "none given: from the zero state to the zero state, tau = 1"};
    return i;
  }

  template <class T, class P>
  static void rhs([[maybe_unused]] const T& t, [[maybe_unused]] const T* x, [[maybe_unused]] const T* u,
                  [[maybe_unused]] const P* p, T* dx) {
    // For Jets, argument-dependent lookup finds attain's Jet overloads instead.
    using std::sin, std::cos, std::tan, std::asin, std::acos, std::exp, std::log, std::sqrt, std::abs,
        std::tanh, std::sinh, std::cosh, std::log10, std::asinh, std::acosh, std::atanh;
#line 12 "specs/forced.toml"
    dx[0] = x[1];
#line 13 "specs/forced.toml"
    dx[1] = ((((-(::attain::inline_model::ipow<2>(p[0]))) * x[0]) + u[0]) + (p[1] * sin(t)));
#line 45 "<generated model code>"
  }
};

ATTAIN_MODEL(InlineForcedOscillator)
)";
  EXPECT_EQ(generate_model_source(oscillator()), expected);
}

TEST(InlineCodegen, AutonomousUnlessTimeAppears) {
  InlineModel m = oscillator();
  m.rhs[1].expression = "-omega^2*x1 + u";
  EXPECT_NE(generate_model_source(m).find("kAutonomous = true;"), std::string::npos);
}

TEST(InlineCodegen, EscapesEveryStringAndOmitsEmptyGroups) {
  InlineModel m;
  m.name = "q\"uote";
  m.spec_path = "dir\\with \"quotes\"\nand newline.toml";
  m.time_unit = "min";
  m.states = {{"x1", "m\xc2\xb2", "line one\nline \"two\""}};
  m.rhs = {{"-x1", 3, 0}};
  const std::string source = generate_model_source(m);
  EXPECT_NE(source.find("struct InlineQUote {"), std::string::npos);
  EXPECT_NE(source.find("    i.name = \"q\\\"uote\";\n"), std::string::npos);
  EXPECT_NE(source.find("    i.summary = \"inline model from dir\\\\with \\\"quotes\\\"\\012and newline.toml\";\n"),
            std::string::npos);
  EXPECT_NE(source.find("    i.time_unit = \"min\";\n"), std::string::npos);
  EXPECT_NE(source.find("        {\"x1\", \"m\\302\\262\", \"line one\\012line \\\"two\\\"\"},\n"), std::string::npos);
  EXPECT_NE(source.find("#line 3 \"dir\\\\with \\\"quotes\\\"\\012and newline.toml\"\n    dx[0] = (-(x[0]));\n"),
            std::string::npos);
  EXPECT_NE(source.find("static constexpr int kControls = 0;"), std::string::npos);
  EXPECT_EQ(source.find("i.controls"), std::string::npos);
  EXPECT_EQ(source.find("i.parameters"), std::string::npos);
  // Each user string sits on one line: no raw newline inside a literal.
  EXPECT_EQ(source.find("line one\n"), std::string::npos);
  // No line for an equation without a known line.
  m.rhs[0].line = 0;
  EXPECT_EQ(generate_model_source(m).find("#line"), std::string::npos);
}

TEST(InlineCodegen, BoundsAndDefaultsAreExact) {
  InlineModel m = oscillator();
  m.controls[0].lower = -0.1;
  m.controls[0].upper = INFINITY;
  m.parameters[0].default_value = 1.0 / 3.0;
  const std::string source = generate_model_source(m);
  EXPECT_NE(source.find("{{\"u\", \"1\", \"force\"}, -0.1, ::std::numeric_limits<double>::infinity()},"),
            std::string::npos);
  EXPECT_NE(source.find("{{\"omega\", \"rad/s\", \"natural frequency\"}, 0.3333333333333333},"), std::string::npos);
}

TEST(InlineCodegen, BadExpressionsAreLocatedInTheSpec) {
  InlineModel m = oscillator();
  m.rhs[1].expression = "-omgea^2*x1";
  try {
    (void)generate_model_source(m);
    ADD_FAILURE() << "accepted";
  } catch (const InlineModelError& error) {
    EXPECT_EQ(error.path(), "specs/forced.toml");
    EXPECT_EQ(error.line(), 13);
    EXPECT_EQ(error.column(), 9);  // 8 + column 1 in the expression
    EXPECT_EQ(std::string(error.what()),
              "specs/forced.toml:13:10: equation of state 'x2': unknown name 'omgea' at column 1 "
              "(declared: x1, x2, u, omega, eps, t)");
  }
  m = oscillator();
  m.rhs.pop_back();
  try {
    (void)generate_model_source(m);
    ADD_FAILURE() << "accepted";
  } catch (const InlineModelError& error) {
    EXPECT_EQ(std::string(error.what()),
              "specs/forced.toml: inline model 'forced oscillator' has 2 states but 1 equations");
  }
  m = oscillator();
  m.parameters[1].name = "x2";
  EXPECT_THROW((void)generate_model_source(m), DeclarationError);
  m = oscillator();
  m.states.clear();
  m.rhs.clear();
  EXPECT_THROW((void)generate_model_source(m), InputError);
}

// The cylindrical robot as a spec would write it, with the built-in's names.
InlineModel inline_cylindrical_robot() {
  const ModelInfo info = models::CylindricalRobot::info();
  InlineModel m;
  m.name = info.name;
  m.spec_path = "specs/robot_inline.toml";
  m.states = info.states;
  m.controls = info.controls;
  m.parameters = info.parameters;
  m.rhs = {
      {"d_dot", 20, 10},
      {"(F + m_k*d*theta_dot*theta_dot + m_l*(d0 + d)*theta_dot*theta_dot)/(m_k + m_l)", 21, 10},
      {"theta_dot", 22, 10},
      {"(T - 2*m_k*d*d_dot*theta_dot - 2*m_l*(d0 + d)*d_dot*theta_dot)/(M_z + M_c + m_k*d*d + m_l*(d0 + d)*(d0 + d))",
       23, 10},
  };
  return m;
}

// What the generator emits for it (checked below), pasted: the same operations
// as models/cylindrical_robot.hpp, where r = d0 + x[0] and ml * r * r is ((ml*r)*r).
struct PastedInlineRobot {
  template <class T, class P>
  static void rhs(const T& /*t*/, const T* x, const T* u, const P* p, T* dx) {
    dx[0] = x[1];
    dx[1] = (((u[0] + (((p[0] * x[0]) * x[3]) * x[3])) + (((p[1] * (p[2] + x[0])) * x[3]) * x[3])) / (p[0] + p[1]));
    dx[2] = x[3];
    dx[3] = (((u[1] - ((((2.0 * p[0]) * x[0]) * x[1]) * x[3])) - ((((2.0 * p[1]) * (p[2] + x[0])) * x[1]) * x[3])) /
             (((p[3] + p[4]) + ((p[0] * x[0]) * x[0])) + ((p[1] * (p[2] + x[0])) * (p[2] + x[0]))));
  }
};
const char* const kPastedRobotLines[] = {
    "    dx[0] = x[1];\n",
    "    dx[1] = (((u[0] + (((p[0] * x[0]) * x[3]) * x[3])) + (((p[1] * (p[2] + x[0])) * x[3]) * x[3])) / (p[0] + "
    "p[1]));\n",
    "    dx[2] = x[3];\n",
    "    dx[3] = (((u[1] - ((((2.0 * p[0]) * x[0]) * x[1]) * x[3])) - ((((2.0 * p[1]) * (p[2] + x[0])) * x[1]) * "
    "x[3])) / (((p[3] + p[4]) + ((p[0] * x[0]) * x[0])) + ((p[1] * (p[2] + x[0])) * (p[2] + x[0]))));\n",
};

TEST(InlineCodegen, CylindricalRobotMatchesTheBuiltInOperationForOperation) {
  const std::string source = generate_model_source(inline_cylindrical_robot());
  for (int i = 0; i < 4; ++i) {
    const std::string line =
        "#line " + std::to_string(20 + i) + " \"specs/robot_inline.toml\"\n" + kPastedRobotLines[i];
    EXPECT_NE(source.find(line), std::string::npos) << line << "\nnot in\n" << source;
  }
  EXPECT_NE(source.find("struct InlineCylindricalRobot {"), std::string::npos);
  EXPECT_NE(source.find("static constexpr int kStates = 4;"), std::string::npos);
  EXPECT_NE(source.find("static constexpr int kControls = 2;"), std::string::npos);
  EXPECT_NE(source.find("static constexpr int kParameters = 5;"), std::string::npos);
  EXPECT_NE(source.find("static constexpr bool kAutonomous = true;"), std::string::npos);
  EXPECT_NE(source.find("{{\"F\", \"N\", \"radial force\"}, -15.0, 15.0},"), std::string::npos);
  EXPECT_NE(source.find("{{\"d0\", \"m\", \"distance from the load to the arm's centre of gravity\"}, 0.37},"),
            std::string::npos);
  EXPECT_TRUE(source.ends_with("\nATTAIN_MODEL(InlineCylindricalRobot)\n"));

  // Same operations, so the same bits: in double and with Jets in every slot.
  const ModelInfo info = models::CylindricalRobot::info();
  const std::vector<double> p = info.default_parameters();
  const double x[4] = {0.21, -0.3, 0.7, 1.9};
  const double u[2] = {-12.5, 3.25};
  double built_in[4];
  double pasted[4];
  models::CylindricalRobot::rhs<double, double>(0.0, x, u, p.data(), built_in);
  PastedInlineRobot::rhs<double, double>(0.0, x, u, p.data(), pasted);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(built_in[i], pasted[i]) << i;

  constexpr int K = 4 + 2 + 5;
  using J = attain::Jet<K>;
  J X[4], U[2], P[5], built_in_jet[4], pasted_jet[4];
  for (int i = 0; i < 4; ++i) X[i] = J(x[i], i);
  for (int j = 0; j < 2; ++j) U[j] = J(u[j], 4 + j);
  for (int k = 0; k < 5; ++k) P[k] = J(p[k], 6 + k);
  const J t(0.0);
  models::CylindricalRobot::rhs<J, J>(t, X, U, P, built_in_jet);
  PastedInlineRobot::rhs<J, J>(t, X, U, P, pasted_jet);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(built_in_jet[i].value(), pasted_jet[i].value()) << i;
    for (int k = 0; k < K; ++k)
      EXPECT_EQ(built_in_jet[i].derivatives()[k], pasted_jet[i].derivatives()[k]) << i << ", " << k;
  }
  // T = Jet, P = double: the combination the RK4 Jacobians use.
  models::CylindricalRobot::rhs<J, double>(t, X, U, p.data(), built_in_jet);
  PastedInlineRobot::rhs<J, double>(t, X, U, p.data(), pasted_jet);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(built_in_jet[i].value(), pasted_jet[i].value()) << i;
    for (int k = 0; k < K; ++k)
      EXPECT_EQ(built_in_jet[i].derivatives()[k], pasted_jet[i].derivatives()[k]) << i << ", " << k;
  }
}

// The helpers the generated code calls, with doubles and Jets mixed.
// Qualified, as in generated code: unqualified, ADL would pick attain's Jet overloads.
namespace fn = ::attain::inline_model;
using Jet2 = attain::Jet<2>;

Jet2 variable(double value, int direction) { return Jet2(value, direction); }

void expect_jet(const Jet2& jet, double value, double d0, double d1) {
  EXPECT_DOUBLE_EQ(jet.value(), value);
  EXPECT_DOUBLE_EQ(jet.derivatives()[0], d0);
  EXPECT_DOUBLE_EQ(jet.derivatives()[1], d1);
}

TEST(InlineFunctions, MinAndMaxPromoteToTheJet) {
  const Jet2 a = variable(3.0, 0);
  static_assert(std::is_same_v<decltype(fn::min(2.0, a)), Jet2>);
  static_assert(std::is_same_v<decltype(fn::max(a, 2.0)), Jet2>);
  static_assert(std::is_same_v<decltype(fn::min(2.0, 1.0)), double>);
  expect_jet(fn::min(2.0, a), 2.0, 0.0, 0.0);
  expect_jet(fn::min(5.0, a), 3.0, 1.0, 0.0);
  expect_jet(fn::min(a, 5.0), 3.0, 1.0, 0.0);
  expect_jet(fn::max(2.0, a), 3.0, 1.0, 0.0);
  expect_jet(fn::max(a, 5.0), 5.0, 0.0, 0.0);
  // A computed argument against a Jet.
  const Jet2 b = variable(4.0, 1);
  expect_jet(fn::min(a * 2.0, b), 4.0, 0.0, 1.0);
  expect_jet(fn::max(a * 2.0, b), 6.0, 2.0, 0.0);
  // Ties: the first argument, as std::min and std::max.
  expect_jet(fn::min(a, 3.0), 3.0, 1.0, 0.0);
  expect_jet(fn::max(3.0, a), 3.0, 0.0, 0.0);
  EXPECT_EQ(fn::min(2.0, 1.0), 1.0);
  EXPECT_EQ(fn::max(2.0, 1.0), 2.0);
}

TEST(InlineFunctions, PowInEveryMix) {
  const Jet2 a = variable(2.0, 0);
  const Jet2 b = variable(3.0, 1);
  // d(a^b) = b a^(b-1) da + a^b log(a) db
  expect_jet(fn::pow(a, b), 8.0, 12.0, 8.0 * std::log(2.0));
  expect_jet(fn::pow(a, 3.0), 8.0, 12.0, 0.0);
  expect_jet(fn::pow(2.0, b), 8.0, 0.0, 8.0 * std::log(2.0));
  expect_jet(fn::pow(a + 1.0, b), 27.0, 27.0, 27.0 * std::log(3.0));
  EXPECT_EQ(fn::pow(2.0, 0.5), std::pow(2.0, 0.5));
  // The value is std::pow's, to the bit, whatever the mix.
  const Jet2 c = variable(1.7, 0);
  const Jet2 e = variable(2.3, 1);
  EXPECT_EQ(fn::pow(c, e).value(), std::pow(1.7, 2.3));
  EXPECT_EQ(fn::pow(1.7, e).value(), std::pow(1.7, 2.3));
  EXPECT_EQ(fn::pow(c, 2.3).value(), std::pow(1.7, 2.3));
  // 0^b for b > 0: the exponent's term is 0, not NaN.
  expect_jet(fn::pow(variable(0.0, 0), b), 0.0, 0.0, 0.0);
  // A negative base with a Jet exponent: that derivative is undefined.
  EXPECT_TRUE(std::isnan(fn::pow(variable(-2.0, 0), b).derivatives()[1]));
}

TEST(InlineFunctions, IntegerPowersMultiplyFromTheLeft) {
  const Jet2 a = variable(1.5, 0);
  const Jet2 cube = fn::ipow<3>(a);
  const Jet2 by_hand = (a * a) * a;
  EXPECT_EQ(cube.value(), by_hand.value());
  EXPECT_EQ(cube.derivatives()[0], by_hand.derivatives()[0]);
  expect_jet(cube, 3.375, 6.75, 0.0);
  expect_jet(fn::ipow<0>(a), 1.0, 0.0, 0.0);
  expect_jet(fn::ipow<1>(a), 1.5, 1.0, 0.0);
  expect_jet(fn::ipow<2>(a * variable(2.0, 1)), 9.0, 12.0, 9.0);  // (a b)^2 at a = 1.5, b = 2
  static_assert(std::is_same_v<decltype(fn::ipow<2>(a * 2.0)), Jet2>);
  EXPECT_EQ(fn::ipow<3>(1.1), (1.1 * 1.1) * 1.1);
  EXPECT_EQ(fn::ipow<0>(0.0), 1.0);
  EXPECT_EQ(fn::ipow<16>(2.0), 65536.0);
}

TEST(InlineFunctions, Atan) {
  // d atan(a) = da / (1 + a^2).
  expect_jet(fn::atan(variable(2.0, 1)), std::atan(2.0), 0.0, 0.2);
  expect_jet(fn::atan(variable(2.0, 1) * 0.5), std::atan(1.0), 0.0, 0.25);
  EXPECT_EQ(fn::atan(0.5), std::atan(0.5));
}

TEST(InlineFunctions, Atan2InEveryMix) {
  const Jet2 y = variable(1.0, 0);
  const Jet2 x = variable(2.0, 1);
  // d fn::atan2(y, x) = (x dy - y dx) / (x^2 + y^2)
  expect_jet(fn::atan2(y, x), std::atan2(1.0, 2.0), 0.4, -0.2);
  expect_jet(fn::atan2(y, 2.0), std::atan2(1.0, 2.0), 0.4, 0.0);
  expect_jet(fn::atan2(1.0, x), std::atan2(1.0, 2.0), 0.0, -0.2);
  EXPECT_EQ(fn::atan2(1.0, 2.0), std::atan2(1.0, 2.0));
}

}  // namespace
}  // namespace attain::inline_model
