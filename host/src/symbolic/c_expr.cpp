#include "symbolic/c_expr.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace obsctl::symbolic {

struct CExpr::Node {
  enum class Kind { Literal, Variable, Neg, Binary, Call, Pow } kind = Kind::Literal;
  // In the double build an operation between two float operands (literals) is done in
  // float; anything touching a variable or a libm result is double.
  bool isFloat = false;
  bool foldsLibm = false;  // a libm call on a variable-free argument, here or below
  bool hasVariable = false;
  double value = 0.0;      // Literal
  int slot = 0;            // Variable
  char op = 0;             // Binary: + - * /
  Function function = Function::Sin;
  std::shared_ptr<const Node> a, b;
};

using Node = CExpr::Node;

namespace {

std::shared_ptr<Node> node(Node::Kind kind) {
  auto n = std::make_shared<Node>();
  n->kind = kind;
  return n;
}

}  // namespace

CExpr::CExpr(std::string text, Level level, std::shared_ptr<const Node> node)
    : text_(std::move(text)), level_(level), node_(std::move(node)) {}

CExpr CExpr::floatLiteral(const std::string& text) {
  if (text.size() < 2 || text.back() != 'f') throw std::logic_error("CExpr: not a float literal: " + text);
  const std::string digits = text.substr(0, text.size() - 1);
  char* end = nullptr;
  // strtof rounds the decimal to the nearest float, as C does for a literal with an f suffix.
  const float v = std::strtof(digits.c_str(), &end);
  if (end != digits.c_str() + digits.size()) throw std::logic_error("CExpr: not a float literal: " + text);
  auto n = node(Node::Kind::Literal);
  n->isFloat = true;
  n->value = static_cast<double>(v);
  // "-2.5f" is unary minus applied to a literal; the value is the same float.
  return CExpr(text, text[0] == '-' ? Level::Unary : Level::Primary, n);
}

CExpr CExpr::variable(const std::string& text, int slot) {
  auto n = node(Node::Kind::Variable);
  n->slot = slot;
  n->hasVariable = true;
  return CExpr(text, Level::Primary, n);
}

CExpr CExpr::call(Function f, const CExpr& arg) {
  static const char* const names[] = {"OBSCTL_SIN", "OBSCTL_COS", "OBSCTL_TAN", "OBSCTL_TANH",
                                      "OBSCTL_EXP", "OBSCTL_SQRT", "OBSCTL_FABS"};
  auto n = node(Node::Kind::Call);
  n->function = f;
  n->a = arg.node_;
  n->hasVariable = arg.node_->hasVariable;
  // fabs and sqrt are exact or correctly rounded wherever they are computed.
  n->foldsLibm = arg.node_->foldsLibm || (!n->hasVariable && f != Function::Fabs && f != Function::Sqrt);
  return CExpr(std::string(names[static_cast<int>(f)]) + "(" + arg.text_ + ")", Level::Primary, n);
}

CExpr CExpr::pow(const CExpr& base, const CExpr& exponent) {
  auto n = node(Node::Kind::Pow);
  n->a = base.node_;
  n->b = exponent.node_;
  n->hasVariable = base.node_->hasVariable || exponent.node_->hasVariable;
  n->foldsLibm = base.node_->foldsLibm || exponent.node_->foldsLibm || !n->hasVariable;
  return CExpr("OBSCTL_POW(" + base.text_ + ", " + exponent.text_ + ")", Level::Primary, n);
}

CExpr CExpr::parenthesised() const { return CExpr("(" + text_ + ")", Level::Primary, node_); }

CExpr CExpr::negated() const {
  if (level_ < Level::Unary || text_.empty() || text_[0] == '-')
    throw std::logic_error("CExpr: '-" + text_ + "' would not read as the negation of " + text_);
  auto n = node(Node::Kind::Neg);
  n->a = node_;
  n->isFloat = node_->isFloat;
  n->hasVariable = node_->hasVariable;
  n->foldsLibm = node_->foldsLibm;
  return CExpr("-" + text_, Level::Unary, n);
}

CExpr CExpr::binary(const CExpr& a, const CExpr& b, char op) {
  const Level level = op == '+' || op == '-' ? Level::Additive : Level::Multiplicative;
  // Left-associative: the left operand may be at this level, the right one must bind tighter.
  if (a.level_ < level || b.level_ <= level)
    throw std::logic_error("CExpr: '" + a.text_ + " " + op + " " + b.text_ + "' needs parentheses");
  auto n = node(Node::Kind::Binary);
  n->op = op;
  n->a = a.node_;
  n->b = b.node_;
  n->isFloat = a.node_->isFloat && b.node_->isFloat;
  n->hasVariable = a.node_->hasVariable || b.node_->hasVariable;
  n->foldsLibm = a.node_->foldsLibm || b.node_->foldsLibm;
  return CExpr(a.text_ + " " + op + " " + b.text_, level, n);
}

CExpr operator+(const CExpr& a, const CExpr& b) { return CExpr::binary(a, b, '+'); }
CExpr operator-(const CExpr& a, const CExpr& b) { return CExpr::binary(a, b, '-'); }
CExpr operator*(const CExpr& a, const CExpr& b) { return CExpr::binary(a, b, '*'); }
CExpr operator/(const CExpr& a, const CExpr& b) { return CExpr::binary(a, b, '/'); }

bool CExpr::foldsLibmCall() const { return node_->foldsLibm; }

CProgram::CProgram(const CExpr& e) {
  emit(*e.node_);
  int depth = 0;
  for (const Step& s : steps_) {
    if (s.op == Op::Literal || s.op == Op::Slot) ++depth;
    else if (s.op >= Op::Add && s.op <= Op::DivF) --depth;
    else if (s.op == Op::Pow) --depth;
    depth_ = std::max(depth_, depth);
  }
}

void CProgram::emit(const CExpr::Node& n) {
  switch (n.kind) {
    case Node::Kind::Literal: steps_.push_back({Op::Literal, 0, n.value}); return;
    case Node::Kind::Variable: steps_.push_back({Op::Slot, n.slot, 0.0}); return;
    case Node::Kind::Neg:
      emit(*n.a);
      steps_.push_back({Op::Neg, 0, 0.0});
      return;
    case Node::Kind::Binary: {
      emit(*n.a);
      emit(*n.b);
      const bool f = n.isFloat;
      Op op = Op::Add;
      switch (n.op) {
        case '+': op = f ? Op::AddF : Op::Add; break;
        case '-': op = f ? Op::SubF : Op::Sub; break;
        case '*': op = f ? Op::MulF : Op::Mul; break;
        default: op = f ? Op::DivF : Op::Div; break;
      }
      steps_.push_back({op, 0, 0.0});
      return;
    }
    case Node::Kind::Call: {
      emit(*n.a);
      static const Op ops[] = {Op::Sin, Op::Cos, Op::Tan, Op::Tanh, Op::Exp, Op::Sqrt, Op::Fabs};
      steps_.push_back({ops[static_cast<int>(n.function)], 0, 0.0});
      return;
    }
    case Node::Kind::Pow:
      emit(*n.a);
      emit(*n.b);
      steps_.push_back({Op::Pow, 0, 0.0});
      return;
  }
}

double CProgram::evaluate(const double* slots) const {
  // Deep enough for any expression of a spec; larger ones take the heap.
  double local[32];
  local[0] = 0.0;  // an empty program (none is built) would read it
  std::vector<double> heap;
  double* stack = local;
  if (depth_ > 32) {
    heap.resize(static_cast<std::size_t>(depth_));
    stack = heap.data();
  }
  int top = -1;
  // A float operation is computed in double and rounded once to float: for + - * / of two
  // floats that is the correctly rounded float result (53 >= 2 * 24 + 2).
  const auto toFloat = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  for (const Step& s : steps_) {
    switch (s.op) {
      case Op::Literal: stack[++top] = s.value; break;
      case Op::Slot: stack[++top] = slots[s.slot]; break;
      case Op::Neg: stack[top] = -stack[top]; break;
      case Op::Add: --top; stack[top] = stack[top] + stack[top + 1]; break;
      case Op::Sub: --top; stack[top] = stack[top] - stack[top + 1]; break;
      case Op::Mul: --top; stack[top] = stack[top] * stack[top + 1]; break;
      case Op::Div: --top; stack[top] = stack[top] / stack[top + 1]; break;
      case Op::AddF: --top; stack[top] = toFloat(stack[top] + stack[top + 1]); break;
      case Op::SubF: --top; stack[top] = toFloat(stack[top] - stack[top + 1]); break;
      case Op::MulF: --top; stack[top] = toFloat(stack[top] * stack[top + 1]); break;
      case Op::DivF: --top; stack[top] = toFloat(stack[top] / stack[top + 1]); break;
      case Op::Sin: stack[top] = std::sin(stack[top]); break;
      case Op::Cos: stack[top] = std::cos(stack[top]); break;
      case Op::Tan: stack[top] = std::tan(stack[top]); break;
      case Op::Tanh: stack[top] = std::tanh(stack[top]); break;
      case Op::Exp: stack[top] = std::exp(stack[top]); break;
      case Op::Sqrt: stack[top] = std::sqrt(stack[top]); break;
      case Op::Fabs: stack[top] = std::fabs(stack[top]); break;
      case Op::Pow: --top; stack[top] = std::pow(stack[top], stack[top + 1]); break;
    }
  }
  return stack[0];
}

}  // namespace obsctl::symbolic
