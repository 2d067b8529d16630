#include "models/inline/observables.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/model/jet.hpp"
#include "models/inline/expression.hpp"
#include "models/inline/functions.hpp"

namespace attain::inline_model {

namespace {

// One observable as a postfix program over a value stack: the parse tree flattened once,
// so that an evaluation walks an array, not a tree of strings.
enum class Op : std::uint8_t {
  kConstant,
  kInput,
  kNegate,
  kAdd,
  kSubtract,
  kMultiply,
  kDivide,
  kIntegerPower,
  kPower,
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kExp,
  kLog,
  kSqrt,
  kAbs,
  kTanh,
  kSinh,
  kCosh,
  kAtan2,
  kMin,
  kMax,
  kLog10,
  kAsinh,
  kAcosh,
  kAtanh,
  kFloor,
  kCeil,
  kLess,
  kLessEqual,
  kGreater,
  kGreaterEqual,
  kEqual,
  kNotEqual,
  kAnd,  // argument: how many operands
  kOr,
  kXor,
  kNot,
  kSelect,  // condition, then-value, else-value
};

struct Instruction {
  Op op = Op::kConstant;
  // kInput: the input's index (t, x, p, q in turn); kIntegerPower: the exponent; kAnd, kOr,
  // kXor: the number of operands.
  int argument = 0;
  double value = 0.0;
};

struct Program {
  std::vector<Instruction> code;
  std::vector<int> inputs_used;  // the inputs it depends on (not t), each once
  int depth = 0;                 // the stack it needs
};

Op function_op(const std::string& name) {
  static const std::pair<const char*, Op> table[] = {
      {"sin", Op::kSin},      {"cos", Op::kCos},       {"tan", Op::kTan},         {"asin", Op::kAsin},
      {"acos", Op::kAcos},    {"atan", Op::kAtan},     {"exp", Op::kExp},         {"log", Op::kLog},
      {"sqrt", Op::kSqrt},    {"abs", Op::kAbs},       {"tanh", Op::kTanh},       {"sinh", Op::kSinh},
      {"cosh", Op::kCosh},    {"pow", Op::kPower},     {"atan2", Op::kAtan2},     {"min", Op::kMin},
      {"max", Op::kMax},      {"log10", Op::kLog10},   {"asinh", Op::kAsinh},     {"acosh", Op::kAcosh},
      {"atanh", Op::kAtanh},  {"floor", Op::kFloor},   {"ceil", Op::kCeil},       {"lt", Op::kLess},
      {"le", Op::kLessEqual}, {"gt", Op::kGreater},    {"ge", Op::kGreaterEqual}, {"eq", Op::kEqual},
      {"ne", Op::kNotEqual},  {"and", Op::kAnd},       {"or", Op::kOr},           {"xor", Op::kXor},
      {"not", Op::kNot},      {"select", Op::kSelect},
  };
  for (const auto& [word, op] : table)
    if (name == word) return op;
  ATTAIN_ASSERT(false, "function '" + name + "' not known to the observables' evaluator");
  return Op::kConstant;
}

bool is_small_integer(const Node& node) {
  if (node.kind != Node::Kind::kNumber || node.text.empty()) return false;
  for (const char c : node.text)
    if (c < '0' || c > '9') return false;
  return node.value <= kMaxIntegerPower;
}

// piecewise(v1, c1, v2, c2, ..., [otherwise]) from its argument `from` on, as the internal
// select(c1, v1, select(c2, v2, ... otherwise)).
Node as_selects(const Node& piecewise, std::size_t from) {
  const std::size_t count = piecewise.args.size();
  if (from + 1 == count) return piecewise.args[from];
  if (from == count) {
    Node nan;
    nan.value = std::numeric_limits<double>::quiet_NaN();
    return nan;
  }
  Node select;
  select.kind = Node::Kind::kCall;
  select.text = "select";
  select.args = {piecewise.args[from + 1], piecewise.args[from], as_selects(piecewise, from + 2)};
  return select;
}

// Appends node's program; returns the stack depth it reaches.
int flatten(const Node& node, const CppNames& index_of, Program& program) {
  const auto input = [&](const std::string& name) { return std::stoi(index_of.find(name)->second); };
  switch (node.kind) {
    case Node::Kind::kNumber:
      program.code.push_back({Op::kConstant, 0, node.value});
      return 1;
    case Node::Kind::kName:
      program.code.push_back({Op::kInput, input(node.text), 0.0});
      return 1;
    case Node::Kind::kNegate: {
      const int d = flatten(node.args.at(0), index_of, program);
      program.code.push_back({Op::kNegate});
      return d;
    }
    case Node::Kind::kPlus:
      return flatten(node.args.at(0), index_of, program);
    case Node::Kind::kBinary: {
      const int left = flatten(node.args.at(0), index_of, program);
      if (node.text == "^" && is_small_integer(node.args.at(1))) {
        program.code.push_back({Op::kIntegerPower, static_cast<int>(node.args[1].value)});
        return left;
      }
      const int right = flatten(node.args.at(1), index_of, program);
      const char o = node.text.at(0);
      program.code.push_back({o == '+'   ? Op::kAdd
                              : o == '-' ? Op::kSubtract
                              : o == '*' ? Op::kMultiply
                              : o == '/' ? Op::kDivide
                                         : Op::kPower});
      return std::max(left, 1 + right);
    }
    case Node::Kind::kCall: {
      if (node.text == "piecewise") return flatten(as_selects(node, 0), index_of, program);
      int depth = 0;
      for (std::size_t k = 0; k < node.args.size(); ++k)
        depth = std::max(depth, static_cast<int>(k) + flatten(node.args[k], index_of, program));
      program.code.push_back({function_op(node.text), static_cast<int>(node.args.size())});
      return depth;
    }
  }
  return 0;
}

// The program's value with S the scalar: double, or Jet<1> for one derivative.
template <class S>
S run(const Program& program, const S* inputs, std::vector<S>& stack) {
  using std::abs, std::acos, std::asin, std::cos, std::cosh, std::exp, std::log, std::sin, std::sinh, std::sqrt,
      std::tan, std::tanh, std::log10, std::asinh, std::acosh, std::atanh;
  stack.resize(static_cast<std::size_t>(program.depth));
  int top = -1;  // the stack's last value
  for (const Instruction& in : program.code) {
    switch (in.op) {
      case Op::kConstant:
        stack[++top] = S(in.value);
        break;
      case Op::kInput:
        stack[++top] = inputs[in.argument];
        break;
      case Op::kNegate:
        stack[top] = -stack[top];
        break;
      case Op::kIntegerPower: {
        // As the compiled models' ipow: K-1 multiplications from the left, x^0 = 1.
        const S base = stack[top];
        S result = S(1.0);
        if (in.argument > 0) {
          result = base;
          for (int k = 1; k < in.argument; ++k) result = result * base;
        }
        stack[top] = result;
        break;
      }
      case Op::kAdd:
      case Op::kSubtract:
      case Op::kMultiply:
      case Op::kDivide:
      case Op::kPower:
      case Op::kAtan2:
      case Op::kMin:
      case Op::kMax: {
        const S b = stack[top--];
        S& a = stack[top];
        switch (in.op) {
          case Op::kAdd:
            a = a + b;
            break;
          case Op::kSubtract:
            a = a - b;
            break;
          case Op::kMultiply:
            a = a * b;
            break;
          case Op::kDivide:
            a = a / b;
            break;
          case Op::kPower:
            a = inline_model::pow(a, b);
            break;
          case Op::kAtan2:
            a = inline_model::atan2(a, b);
            break;
          case Op::kMin:
            a = inline_model::min(a, b);
            break;
          default:
            a = inline_model::max(a, b);
            break;
        }
        break;
      }
      case Op::kLess:
      case Op::kLessEqual:
      case Op::kGreater:
      case Op::kGreaterEqual:
      case Op::kEqual:
      case Op::kNotEqual: {
        const double b = value_of(stack[top--]);
        const double a = value_of(stack[top]);
        const bool holds = in.op == Op::kLess           ? a < b
                           : in.op == Op::kLessEqual    ? a <= b
                           : in.op == Op::kGreater      ? a > b
                           : in.op == Op::kGreaterEqual ? a >= b
                           : in.op == Op::kEqual        ? a == b
                                                        : a != b;
        stack[top] = S(holds ? 1.0 : 0.0);
        break;
      }
      case Op::kAnd:
      case Op::kOr:
      case Op::kXor: {
        int true_count = 0;
        for (int k = 0; k < in.argument; ++k) true_count += value_of(stack[top - k]) != 0.0 ? 1 : 0;
        top -= in.argument - 1;
        const bool holds = in.op == Op::kAnd  ? true_count == in.argument
                           : in.op == Op::kOr ? true_count > 0
                                              : true_count % 2 == 1;
        stack[top] = S(holds ? 1.0 : 0.0);
        break;
      }
      case Op::kNot:
        stack[top] = S(value_of(stack[top]) != 0.0 ? 0.0 : 1.0);
        break;
      case Op::kSelect: {
        const S otherwise = stack[top--];
        const S then = stack[top--];
        if (value_of(stack[top]) != 0.0)
          stack[top] = then;
        else
          stack[top] = otherwise;
        break;
      }
      case Op::kLog10:
        stack[top] = log10(stack[top]);
        break;
      case Op::kAsinh:
        stack[top] = asinh(stack[top]);
        break;
      case Op::kAcosh:
        stack[top] = acosh(stack[top]);
        break;
      case Op::kAtanh:
        stack[top] = atanh(stack[top]);
        break;
      case Op::kFloor:
        stack[top] = inline_model::floor(stack[top]);
        break;
      case Op::kCeil:
        stack[top] = inline_model::ceil(stack[top]);
        break;
      case Op::kSin:
        stack[top] = sin(stack[top]);
        break;
      case Op::kCos:
        stack[top] = cos(stack[top]);
        break;
      case Op::kTan:
        stack[top] = tan(stack[top]);
        break;
      case Op::kAsin:
        stack[top] = asin(stack[top]);
        break;
      case Op::kAcos:
        stack[top] = acos(stack[top]);
        break;
      case Op::kAtan:
        stack[top] = inline_model::atan(stack[top]);
        break;
      case Op::kExp:
        stack[top] = exp(stack[top]);
        break;
      case Op::kLog:
        stack[top] = log(stack[top]);
        break;
      case Op::kSqrt:
        stack[top] = sqrt(stack[top]);
        break;
      case Op::kAbs:
        stack[top] = abs(stack[top]);
        break;
      case Op::kTanh:
        stack[top] = tanh(stack[top]);
        break;
      case Op::kSinh:
        stack[top] = sinh(stack[top]);
        break;
      case Op::kCosh:
        stack[top] = cosh(stack[top]);
        break;
    }
  }
  return stack[0];
}

class ExpressionObservation final : public ObservationFunction {
 public:
  ExpressionObservation(std::vector<NamedQuantity> outputs, std::vector<Parameter> parameters, int n, int np,
                        std::vector<Program> programs)
      : ObservationFunction(std::move(outputs), std::move(parameters)),
        n_(n),
        np_(np),
        programs_(std::move(programs)) {}

  double evaluate(int o, double t, const double* x, const double* p, const double* q, double* hx, double* hp,
                  double* hq) const override {
    const Program& program = programs_.at(static_cast<std::size_t>(o));
    const int nq = num_parameters();
    const int inputs = 1 + n_ + np_ + nq;
    std::vector<double> values(static_cast<std::size_t>(inputs));
    values[0] = t;
    std::copy(x, x + n_, values.begin() + 1);
    std::copy(p, p + np_, values.begin() + 1 + n_);
    std::copy(q, q + nq, values.begin() + 1 + n_ + np_);
    std::vector<double> stack;
    const double y = run(program, values.data(), stack);
    if (hx == nullptr) return y;
    std::fill(hx, hx + n_, 0.0);
    std::fill(hp, hp + np_, 0.0);
    std::fill(hq, hq + nq, 0.0);
    // One forward pass per input the expression uses, each seeding that input alone.
    std::vector<Jet<1>> jets(values.begin(), values.end());
    std::vector<Jet<1>> jet_stack;
    for (const int u : program.inputs_used) {
      jets[u] = Jet<1>(values[u], 0);
      const double slope = run(program, jets.data(), jet_stack).derivatives()[0];
      jets[u] = Jet<1>(values[u]);
      const int k = u - 1;
      if (k < n_)
        hx[k] = slope;
      else if (k < n_ + np_)
        hp[k - n_] = slope;
      else
        hq[k - n_ - np_] = slope;
    }
    return y;
  }

 private:
  int n_, np_;
  std::vector<Program> programs_;
};

}  // namespace

ObservationPtr make_expression_observation(const std::vector<ObservableDefinition>& observables, const ModelInfo& model,
                                           const std::vector<Parameter>& own_parameters, const std::string& spec_path) {
  Declarations declared;
  for (const NamedQuantity& s : model.states) declared.states.push_back(s.name);
  for (const Parameter& p : model.parameters) declared.parameters.push_back(p.name);
  for (const Parameter& p : own_parameters) declared.parameters.push_back(p.name);
  validate_declarations(declared);
  // Each name's index among the evaluator's inputs: t, then x, p and q.
  CppNames index_of;
  index_of["t"] = "0";
  int next = 1;
  for (const std::string& name : declared.states) index_of[name] = std::to_string(next++);
  for (const std::string& name : declared.parameters) index_of[name] = std::to_string(next++);

  std::vector<Program> programs;
  std::vector<NamedQuantity> outputs;
  for (const ObservableDefinition& d : observables) {
    for (const NamedQuantity& before : outputs)
      if (before.name == d.output.name)
        throw DeclarationError("two observables are named '" + d.output.name + "'", d.output.name);
    ParsedExpression parsed;
    try {
      parsed = parse_expression(d.formula.expression, declared);
    } catch (const ExpressionError& e) {
      const int column = d.formula.column + e.column();
      const std::string at = d.formula.line > 0 ? spec_path + ":" + std::to_string(d.formula.line) + ":" +
                                                      std::to_string(column + 1) + ": "
                                                : spec_path + ": ";
      throw InlineModelError(at + "observable '" + d.output.name + "': " + e.what(), spec_path, d.formula.line, column);
    }
    Program program;
    program.depth = flatten(parsed.root, index_of, program);
    for (const std::string& name : parsed.names_used)
      if (name != "t") program.inputs_used.push_back(std::stoi(index_of.find(name)->second));
    programs.push_back(std::move(program));
    outputs.push_back(d.output);
  }
  return std::make_shared<ExpressionObservation>(std::move(outputs), own_parameters, model.num_states(),
                                                 model.num_parameters(), std::move(programs));
}

}  // namespace attain::inline_model
