// Tokenizer, recursive-descent parser and C++ emitter for inline-model
// expressions (grammar and reasons in expression.hpp).
#include "models/inline/expression.hpp"

#include <algorithm>
#include <iterator>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <system_error>

namespace attain::inline_model {

namespace {

struct Function {
  std::string_view name;
  int min_args, max_args;  // max_args -1: any number from min_args
  // Emitted as ::attain::inline_model::<cpp> (functions.hpp) when cpp is not empty, else
  // unqualified after `using std::name;`.
  std::string_view cpp;
};

// piecewise(v1, c1, v2, c2, ..., [otherwise]) is SBML's: the value of the first condition
// that holds (NaN when none does and there is no otherwise). Conditions are numbers, true
// when not 0, made by the comparisons and logical functions (1 or 0, of no derivative).
constexpr Function kFunctions[] = {
    {"sin", 1, 1, ""},
    {"cos", 1, 1, ""},
    {"tan", 1, 1, ""},
    {"asin", 1, 1, ""},
    {"acos", 1, 1, ""},
    {"atan", 1, 1, "atan"},
    {"exp", 1, 1, ""},
    {"log", 1, 1, ""},
    {"log10", 1, 1, ""},
    {"sqrt", 1, 1, ""},
    {"abs", 1, 1, ""},
    {"tanh", 1, 1, ""},
    {"sinh", 1, 1, ""},
    {"cosh", 1, 1, ""},
    {"asinh", 1, 1, ""},
    {"acosh", 1, 1, ""},
    {"atanh", 1, 1, ""},
    {"floor", 1, 1, "floor"},
    {"ceil", 1, 1, "ceil"},
    {"pow", 2, 2, "pow"},
    {"atan2", 2, 2, "atan2"},
    {"min", 2, 2, "min"},
    {"max", 2, 2, "max"},
    {"lt", 2, 2, "lt"},
    {"le", 2, 2, "le"},
    {"gt", 2, 2, "gt"},
    {"ge", 2, 2, "ge"},
    {"eq", 2, 2, "eq"},
    {"ne", 2, 2, "ne"},
    {"and", 1, -1, "logical_and"},
    {"or", 1, -1, "logical_or"},
    {"xor", 1, -1, "logical_xor"},
    {"not", 1, 1, "logical_not"},
    {"piecewise", 1, -1, "select"},
};

const Function* find_function(std::string_view name) {
  for (const Function& f : kFunctions)
    if (f.name == name) return &f;
  return nullptr;
}

std::string function_list() {
  std::string list;
  for (const Function& f : kFunctions) {
    if (!list.empty()) list += ", ";
    list += f.name;
  }
  return list;
}

bool is_identifier_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_identifier_char(char c) { return is_identifier_start(c) || is_digit(c); }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// A character as it should appear in a message: itself when printable ASCII, a
// whole UTF-8 sequence when one starts here, \xNN otherwise.
std::string character_at(std::string_view text, std::size_t at) {
  const auto c = static_cast<unsigned char>(text[at]);
  if (c >= 0x20 && c < 0x7f) return std::string(1, static_cast<char>(c));
  std::size_t length = 0;
  if ((c & 0xe0) == 0xc0)
    length = 2;
  else if ((c & 0xf0) == 0xe0)
    length = 3;
  else if ((c & 0xf8) == 0xf0)
    length = 4;
  if (length > 0 && at + length <= text.size()) {
    bool continuation = true;
    for (std::size_t k = 1; k < length; ++k)
      continuation = continuation && (static_cast<unsigned char>(text[at + k]) & 0xc0) == 0x80;
    if (continuation) return std::string(text.substr(at, length));
  }
  char escaped[8];
  std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
  return escaped;
}

std::string at_column(int column) { return " at column " + std::to_string(column); }

struct Token {
  enum class Kind { kNumber, kName, kOperator, kOpen, kClose, kComma, kEnd };
  Kind kind;
  std::string text;
  int column;
  double value = 0.0;
};

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  std::size_t at = 0;
  while (at < text.size()) {
    const char c = text[at];
    const int column = static_cast<int>(at);
    if (is_space(c)) {
      ++at;
    } else if (is_identifier_start(c)) {
      std::size_t end = at;
      while (end < text.size() && is_identifier_char(text[end])) ++end;
      tokens.push_back({Token::Kind::kName, std::string(text.substr(at, end - at)), column});
      at = end;
    } else if (is_digit(c) || (c == '.' && at + 1 < text.size() && is_digit(text[at + 1]))) {
      std::size_t end = at;
      while (end < text.size() && is_digit(text[end])) ++end;
      if (end < text.size() && text[end] == '.') {
        ++end;
        while (end < text.size() && is_digit(text[end])) ++end;
      }
      if (end < text.size() && (text[end] == 'e' || text[end] == 'E')) {
        std::size_t exponent = end + 1;
        if (exponent < text.size() && (text[exponent] == '+' || text[exponent] == '-')) ++exponent;
        if (exponent >= text.size() || !is_digit(text[exponent])) {
          // Take the rest of the would-be number into the message ("1e" in "1e+x").
          std::size_t shown = exponent;
          while (shown < text.size() && is_identifier_char(text[shown])) ++shown;
          const std::string literal(text.substr(at, shown - at));
          throw ExpressionError(
              "malformed number '" + literal + "'" + at_column(column) + " (the exponent needs digits, as in 1e-3)",
              column, literal);
        }
        end = exponent;
        while (end < text.size() && is_digit(text[end])) ++end;
      }
      const std::string literal(text.substr(at, end - at));
      double value = 0.0;
      const auto [last, error] = std::from_chars(literal.data(), literal.data() + literal.size(), value);
      if (error == std::errc::result_out_of_range)
        throw ExpressionError("number '" + literal + "'" + at_column(column) + " is out of the range of a double",
                              column, literal);
      ATTAIN_ASSERT(error == std::errc() && last == literal.data() + literal.size(),
                    "the tokenizer's number '" + literal + "' is not one from_chars reads");
      tokens.push_back({Token::Kind::kNumber, literal, column, value});
      at = end;
    } else if (c == '+' || c == '-' || c == '*' || c == '/' || c == '^') {
      tokens.push_back({Token::Kind::kOperator, std::string(1, c), column});
      ++at;
    } else if (c == '(') {
      tokens.push_back({Token::Kind::kOpen, "(", column});
      ++at;
    } else if (c == ')') {
      tokens.push_back({Token::Kind::kClose, ")", column});
      ++at;
    } else if (c == ',') {
      tokens.push_back({Token::Kind::kComma, ",", column});
      ++at;
    } else {
      const std::string shown = character_at(text, at);
      throw ExpressionError("unexpected character '" + shown + "'" + at_column(column), column, shown);
    }
  }
  tokens.push_back({Token::Kind::kEnd, "", static_cast<int>(text.size())});
  return tokens;
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, const Declarations& declared)
      : tokens_(std::move(tokens)), declared_(declared.all()) {}

  ParsedExpression parse() {
    if (peek().kind == Token::Kind::kEnd) throw ExpressionError("empty expression", 0, "");
    ParsedExpression parsed;
    parsed.root = parse_sum();
    const Token& rest = peek();
    if (rest.kind == Token::Kind::kClose)
      throw ExpressionError("unbalanced parenthesis: ')'" + at_column(rest.column) + " has no matching '('",
                            rest.column, rest.text);
    if (rest.kind != Token::Kind::kEnd)
      throw ExpressionError("unexpected '" + rest.text + "'" + at_column(rest.column) + " (expected an operator)",
                            rest.column, rest.text);
    parsed.names_used = std::move(names_used_);
    return parsed;
  }

 private:
  const Token& peek() const { return tokens_[next_]; }
  const Token& take() { return tokens_[next_++]; }
  bool at_operator(char op) const { return peek().kind == Token::Kind::kOperator && peek().text[0] == op; }

  // One level of nesting for as long as it lives.
  class Nesting {
   public:
    Nesting(Parser& parser, const Token& token) : parser_(parser) {
      if (++parser_.nesting_ > kMaxNesting)
        throw ExpressionError("expression nested deeper than " + std::to_string(kMaxNesting) +
                                  " levels (parentheses, signs, exponents, calls)" + at_column(token.column),
                              token.column, token.text);
    }
    ~Nesting() { --parser_.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& parser_;
  };

  static Node make(Node::Kind kind, const Token& token, std::vector<Node> args) {
    Node node;
    node.kind = kind;
    node.text = token.text;
    node.column = token.column;
    for (const Node& arg : args) node.height = std::max(node.height, arg.height + 1);
    if (node.height > kMaxHeight)
      throw ExpressionError("expression too long: more than " + std::to_string(kMaxHeight) + " operations chained" +
                                at_column(token.column),
                            token.column, token.text);
    node.args = std::move(args);
    return node;
  }

  Node parse_sum() {
    Node left = parse_product();
    while (at_operator('+') || at_operator('-')) {
      const Token& op = take();
      Node right = parse_product();
      std::vector<Node> args;
      args.push_back(std::move(left));
      args.push_back(std::move(right));
      left = make(Node::Kind::kBinary, op, std::move(args));
    }
    return left;
  }

  Node parse_product() {
    Node left = parse_unary();
    while (at_operator('*') || at_operator('/')) {
      const Token& op = take();
      Node right = parse_unary();
      std::vector<Node> args;
      args.push_back(std::move(left));
      args.push_back(std::move(right));
      left = make(Node::Kind::kBinary, op, std::move(args));
    }
    return left;
  }

  Node parse_unary() {
    if (at_operator('-') || at_operator('+')) {
      const Token& sign = take();
      const Nesting level(*this, sign);
      std::vector<Node> args;
      args.push_back(parse_unary());
      return make(sign.text == "-" ? Node::Kind::kNegate : Node::Kind::kPlus, sign, std::move(args));
    }
    return parse_power();
  }

  Node parse_power() {
    Node base = parse_primary();
    if (!at_operator('^')) return base;
    const Token& op = take();
    const Nesting level(*this, op);
    Node exponent = parse_unary();  // right-associative: a^b^c = a^(b^c); a^-b allowed
    std::vector<Node> args;
    args.push_back(std::move(base));
    args.push_back(std::move(exponent));
    return make(Node::Kind::kBinary, op, std::move(args));
  }

  Node parse_primary() {
    const Token& token = peek();
    switch (token.kind) {
      case Token::Kind::kNumber: {
        take();
        Node node = make(Node::Kind::kNumber, token, {});
        node.value = token.value;
        return node;
      }
      case Token::Kind::kName:
        return parse_name_or_call();
      case Token::Kind::kOpen: {
        take();
        const Nesting level(*this, token);
        Node inner = parse_sum();
        expect_close(token);
        return inner;
      }
      case Token::Kind::kEnd:
        throw ExpressionError("expected a number, a name or '(' but the expression ends" + at_column(token.column),
                              token.column, "");
      default:
        throw ExpressionError(
            "expected a number, a name or '(' but found '" + token.text + "'" + at_column(token.column), token.column,
            token.text);
    }
  }

  Node parse_name_or_call() {
    const Token& name = take();
    const bool called = peek().kind == Token::Kind::kOpen;
    const Function* function = find_function(name.text);
    if (!called) {
      if (function != nullptr)
        throw ExpressionError(
            "function '" + name.text + "'" + at_column(name.column) + " needs its arguments in parentheses",
            name.column, name.text);
      if (name.text != "t" && std::find(declared_.begin(), declared_.end(), name.text) == declared_.end())
        throw ExpressionError(
            "unknown name '" + name.text + "'" + at_column(name.column) + " (declared: " + declared_list() + ")",
            name.column, name.text);
      if (std::find(names_used_.begin(), names_used_.end(), name.text) == names_used_.end())
        names_used_.push_back(name.text);
      return make(Node::Kind::kName, name, {});
    }
    if (function == nullptr)
      throw ExpressionError(
          "unknown function '" + name.text + "'" + at_column(name.column) + " (functions: " + function_list() + ")",
          name.column, name.text);
    const Token& open = take();
    const Nesting level(*this, open);
    std::vector<Node> args;
    args.push_back(parse_sum());
    while (peek().kind == Token::Kind::kComma) {
      take();
      args.push_back(parse_sum());
    }
    expect_close(open);
    const int count = static_cast<int>(args.size());
    if (count < function->min_args || (function->max_args >= 0 && count > function->max_args)) {
      const std::string wanted =
          function->max_args == function->min_args
              ? std::to_string(function->min_args) + " argument" + (function->min_args == 1 ? "" : "s")
              : "at least " + std::to_string(function->min_args) + " argument" + (function->min_args == 1 ? "" : "s");
      throw ExpressionError("function '" + name.text + "'" + at_column(name.column) + " takes " + wanted + ", not " +
                                std::to_string(count),
                            name.column, name.text);
    }
    return make(Node::Kind::kCall, name, std::move(args));
  }

  void expect_close(const Token& open) {
    const Token& token = peek();
    if (token.kind == Token::Kind::kClose) {
      take();
      return;
    }
    if (token.kind == Token::Kind::kEnd)
      throw ExpressionError("unbalanced parenthesis: '('" + at_column(open.column) + " is not closed", open.column,
                            open.text);
    throw ExpressionError(
        "unexpected '" + token.text + "'" + at_column(token.column) + " (expected an operator or ')')", token.column,
        token.text);
  }

  std::string declared_list() const {
    std::string list;
    for (const std::string& name : declared_) list += name + ", ";
    return list + "t";
  }

  std::vector<Token> tokens_;
  std::size_t next_ = 0;
  std::vector<std::string> declared_;
  std::vector<std::string> names_used_;
  int nesting_ = 0;
};

// C++20 keywords and alternative tokens: a declared name stays usable as an
// identifier wherever it ends up (a hand-written model, a generated one's comments).
constexpr std::string_view kCppKeywords[] = {
    "alignas",     "alignof",   "and",        "and_eq",    "asm",      "auto",         "bitand",
    "bitor",       "bool",      "break",      "case",      "catch",    "char",         "char8_t",
    "char16_t",    "char32_t",  "class",      "compl",     "concept",  "const",        "consteval",
    "constexpr",   "constinit", "const_cast", "continue",  "co_await", "co_return",    "co_yield",
    "decltype",    "default",   "delete",     "do",        "double",   "dynamic_cast", "else",
    "enum",        "explicit",  "export",     "extern",    "false",    "float",        "for",
    "friend",      "goto",      "if",         "inline",    "int",      "long",         "mutable",
    "namespace",   "new",       "noexcept",   "not",       "not_eq",   "nullptr",      "operator",
    "or",          "or_eq",     "private",    "protected", "public",   "register",     "reinterpret_cast",
    "requires",    "return",    "short",      "signed",    "sizeof",   "static",       "static_assert",
    "static_cast", "struct",    "switch",     "template",  "this",     "thread_local", "throw",
    "true",        "try",       "typedef",    "typeid",    "typename", "union",        "unsigned",
    "using",       "virtual",   "void",       "volatile",  "wchar_t",  "while",        "xor",
    "xor_eq",      "final",     "override",   "import",    "module",
};

// t is time in every expression. The rhs's argument names (x, u, p, dx) need no
// reserving: a declared name is always emitted as x[i], u[i] or p[i], never as
// itself, and `u` is the usual name of a single control.
constexpr std::string_view kReservedNames[] = {"t"};

void validate_name(const std::string& name, const std::string& role) {
  const bool identifier =
      !name.empty() && is_identifier_start(name[0]) && std::all_of(name.begin(), name.end(), is_identifier_char);
  if (!identifier) {
    std::string shown;
    for (std::size_t k = 0; k < name.size();) {
      const std::string character = character_at(name, k);
      shown += character;
      k += character.starts_with("\\x") ? 1 : character.size();  // an escaped byte, or a whole character
    }
    throw DeclarationError(
        role + " name '" + shown + "' is not an identifier (letters, digits and '_', not starting with a digit)", name);
  }
  if (std::ranges::find(kCppKeywords, name) != std::end(kCppKeywords))
    throw DeclarationError(role + " name '" + name + "' is a C++ keyword", name);
  if (std::ranges::find(kReservedNames, name) != std::end(kReservedNames))
    throw DeclarationError(role + " name '" + name + "' is reserved (t is time)", name);
  if (find_function(name) != nullptr)
    throw DeclarationError(role + " name '" + name + "' is the name of a function", name);
}

bool is_small_integer_literal(const Node& node) {
  return node.kind == Node::Kind::kNumber && !node.text.empty() &&
         std::all_of(node.text.begin(), node.text.end(), is_digit) && node.value <= kMaxIntegerPower;
}

}  // namespace

bool ParsedExpression::uses(std::string_view name) const {
  return std::find(names_used.begin(), names_used.end(), name) != names_used.end();
}

std::vector<std::string> Declarations::all() const {
  std::vector<std::string> names = states;
  names.insert(names.end(), controls.begin(), controls.end());
  names.insert(names.end(), parameters.begin(), parameters.end());
  return names;
}

void validate_declarations(const Declarations& declared) {
  std::map<std::string, std::string> role_of;
  const auto check = [&](const std::vector<std::string>& names, const std::string& role) {
    for (const std::string& name : names) {
      validate_name(name, role);
      const auto [it, inserted] = role_of.emplace(name, role);
      if (!inserted) throw DeclarationError(role + " name '" + name + "' is already declared as a " + it->second, name);
    }
  };
  check(declared.states, "state");
  check(declared.controls, "control");
  check(declared.parameters, "parameter");
}

ParsedExpression parse_expression(std::string_view text, const Declarations& declared) {
  return Parser(tokenize(text), declared).parse();
}

CppNames rhs_argument_names(const Declarations& declared) {
  CppNames names;
  const auto add = [&](const std::vector<std::string>& group, const char* array) {
    for (std::size_t i = 0; i < group.size(); ++i) names[group[i]] = std::string(array) + "[" + std::to_string(i) + "]";
  };
  add(declared.states, "x");
  add(declared.controls, "u");
  add(declared.parameters, "p");
  names["t"] = "t";
  return names;
}

std::string double_literal(double value) {
  if (std::isnan(value)) return "::std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(value))
    return value > 0 ? "::std::numeric_limits<double>::infinity()" : "(-::std::numeric_limits<double>::infinity())";
  char buffer[64];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  ATTAIN_ASSERT(error == std::errc(), "to_chars of a double needs at most 64 characters");
  std::string literal(buffer, end);
  // "1e+20" and "0.5" are double literals already; "2" is an int.
  if (literal.find_first_of(".e") == std::string::npos) literal += ".0";
  return literal;
}

std::string emit_cpp(const Node& node, const CppNames& names) {
  switch (node.kind) {
    case Node::Kind::kNumber:
      return double_literal(node.value);
    case Node::Kind::kName: {
      const auto it = names.find(node.text);
      ATTAIN_ASSERT(it != names.end(), "no C++ spelling for the name '" + node.text + "'");
      return it->second;
    }
    case Node::Kind::kNegate:
      return "(-(" + emit_cpp(node.args.at(0), names) + "))";
    case Node::Kind::kPlus:  // the identity
      return emit_cpp(node.args.at(0), names);
    case Node::Kind::kBinary: {
      const std::string left = emit_cpp(node.args.at(0), names);
      if (node.text == "^") {
        const Node& exponent = node.args.at(1);
        if (is_small_integer_literal(exponent))
          return "::attain::inline_model::ipow<" + std::to_string(static_cast<int>(exponent.value)) + ">(" + left + ")";
        return "::attain::inline_model::pow(" + left + ", " + emit_cpp(exponent, names) + ")";
      }
      return "(" + left + " " + node.text + " " + emit_cpp(node.args.at(1), names) + ")";
    }
    case Node::Kind::kCall: {
      const Function* function = find_function(node.text);
      const int count = static_cast<int>(node.args.size());
      ATTAIN_ASSERT(
          function != nullptr && count >= function->min_args && (function->max_args < 0 || count <= function->max_args),
          "call of '" + node.text + "' not checked by the parser");
      if (node.text == "piecewise") {
        // select(c1, v1, select(c2, v2, ... otherwise)): every branch is evaluated (none has side
        // effects) and the first true condition's value returned, with its derivatives.
        std::string call = count % 2 == 1 ? emit_cpp(node.args.back(), names)
                                          : std::string("::std::numeric_limits<double>::quiet_NaN()");
        for (int k = count / 2 - 1; k >= 0; --k)
          call = "::attain::inline_model::select(" + emit_cpp(node.args[2 * k + 1], names) + ", " +
                 emit_cpp(node.args[2 * k], names) + ", " + call + ")";
        return call;
      }
      std::string call =
          (function->cpp.empty() ? std::string(node.text) : "::attain::inline_model::" + std::string(function->cpp)) +
          "(";
      for (std::size_t k = 0; k < node.args.size(); ++k) call += (k ? ", " : "") + emit_cpp(node.args[k], names);
      return call + ")";
    }
  }
  ATTAIN_ASSERT(false, "unknown node kind");
  return {};
}

long count_nodes(const Node& node) {
  long n = 1;
  for (const Node& a : node.args) n += count_nodes(a);
  return n;
}

}  // namespace attain::inline_model
