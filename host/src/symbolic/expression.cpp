#include "symbolic/expression.hpp"

#include <cmath>

#include "symbolic/detail.hpp"

namespace obsctl::symbolic {

bool Interval::isFinite() const { return std::isfinite(lo) && std::isfinite(hi); }

Expression::Expression(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Expression::Expression(const Expression& other)
    : impl_(other.impl_ ? std::make_unique<Impl>(*other.impl_) : nullptr) {}
Expression& Expression::operator=(const Expression& other) {
  if (this != &other) impl_ = other.impl_ ? std::make_unique<Impl>(*other.impl_) : nullptr;
  return *this;
}
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

Expression Expression::parse(const std::string& text, const SymbolTable& table) {
  auto impl = std::make_unique<Impl>();
  impl->ex = detail::parseText(text, table, impl->symbols);
  return Expression(std::move(impl));
}

Expression Expression::derivative(std::size_t variableIndex) const {
  if (variableIndex >= impl_->symbols.size()) throw std::out_of_range("derivative: no such variable");
  auto impl = std::make_unique<Impl>();
  impl->symbols = impl_->symbols;
  impl->ex = impl_->ex.diff(impl_->symbols[variableIndex]);
  // Differentiation only produces supported pieces, but a coefficient can leave the double
  // range (d/dx of 1e308*x^3).
  detail::checkSupported(impl->ex, impl->symbols);
  return Expression(std::move(impl));
}

bool Expression::dependsOn(std::size_t variableIndex) const {
  return variableIndex < impl_->symbols.size() && impl_->ex.has(impl_->symbols[variableIndex]);
}

bool Expression::isConstant() const { return !detail::hasVariable(impl_->ex, impl_->symbols); }

double Expression::evaluate(const std::vector<double>& values) const {
  // A constant needs no values, so callers may pass none.
  if (values.size() != impl_->symbols.size() && !(values.empty() && isConstant())) {
    throw std::invalid_argument("evaluate: wrong number of values");
  }
  return detail::evaluate(impl_->ex, impl_->symbols, values);
}

namespace {

// Post-order steps of detail::evaluate's walk: operands of a sum or product in GiNaC's order,
// folded left to right as evaluate() folds them.
template <typename Step, typename Op>
void flatten(const GiNaC::ex& e, const detail::Symbols& symbols, std::vector<Step>& out) {
  using detail::Function;
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    out.push_back({Op::Constant, 0, GiNaC::ex_to<GiNaC::numeric>(e).to_double()});
    return;
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    out.push_back({Op::Variable, static_cast<int>(detail::indexOf(e, symbols)), 0.0});
    return;
  }
  if (GiNaC::is_a<GiNaC::constant>(e)) {
    out.push_back({Op::Constant, 0, detail::kPi});
    return;
  }
  for (std::size_t i = 0; i < (GiNaC::is_a<GiNaC::power>(e) ? 1 : e.nops()); ++i) flatten<Step, Op>(e.op(i), symbols, out);
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    out.push_back({GiNaC::is_a<GiNaC::add>(e) ? Op::Add : Op::Mul, static_cast<int>(e.nops()), 0.0});
    return;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const auto& r = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
    out.push_back({r == GiNaC::numeric(1, 2) ? Op::Sqrt : Op::Pow, 0, r.to_double()});
    return;
  }
  switch (detail::functionOf(e)) {
    case Function::Sin: out.push_back({Op::Sin, 0, 0.0}); return;
    case Function::Cos: out.push_back({Op::Cos, 0, 0.0}); return;
    case Function::Tan: out.push_back({Op::Tan, 0, 0.0}); return;
    case Function::Tanh: out.push_back({Op::Tanh, 0, 0.0}); return;
    case Function::Exp: out.push_back({Op::Exp, 0, 0.0}); return;
    case Function::Abs: out.push_back({Op::Abs, 0, 0.0}); return;
  }
}

}  // namespace

CompiledExpression Expression::compiled() const {
  CompiledExpression c;
  flatten<CompiledExpression::Step, CompiledExpression::Op>(impl_->ex, impl_->symbols, c.steps_);
  return c;
}

double CompiledExpression::operator()(const double* values) const {
  std::vector<double> stack;
  stack.reserve(steps_.size());
  for (const Step& s : steps_) {
    switch (s.op) {
      case Op::Constant: stack.push_back(s.value); break;
      case Op::Variable: stack.push_back(values[s.index]); break;
      case Op::Add:
      case Op::Mul: {
        const std::size_t first = stack.size() - static_cast<std::size_t>(s.index);
        double r = stack[first];
        for (std::size_t i = first + 1; i < stack.size(); ++i) r = s.op == Op::Add ? r + stack[i] : r * stack[i];
        stack.resize(first);
        stack.push_back(r);
        break;
      }
      case Op::Sqrt: stack.back() = std::sqrt(stack.back()); break;
      case Op::Pow: stack.back() = std::pow(stack.back(), s.value); break;
      case Op::Sin: stack.back() = std::sin(stack.back()); break;
      case Op::Cos: stack.back() = std::cos(stack.back()); break;
      case Op::Tan: stack.back() = std::tan(stack.back()); break;
      case Op::Tanh: stack.back() = std::tanh(stack.back()); break;
      case Op::Exp: stack.back() = std::exp(stack.back()); break;
      case Op::Abs: stack.back() = std::fabs(stack.back()); break;
    }
  }
  return stack.back();
}

Interval Expression::bound(const std::vector<Interval>& box) const {
  return detail::bound(impl_->ex, impl_->symbols, box);
}

std::string Expression::toC(const CodegenOptions& options) const {
  return detail::print(impl_->ex, impl_->symbols, &options.variableNames);
}

CExpr Expression::toCExpr(const std::vector<CExpr>& variables) const {
  return detail::printC(impl_->ex, impl_->symbols, variables);
}

std::string Expression::toString() const { return detail::print(impl_->ex, impl_->symbols, nullptr); }

namespace detail {

double evaluate(const GiNaC::ex& e, const Symbols& symbols, const std::vector<double>& values) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
  if (GiNaC::is_a<GiNaC::symbol>(e)) return values.at(indexOf(e, symbols));
  if (GiNaC::is_a<GiNaC::constant>(e)) return kPi;
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    const bool sum = GiNaC::is_a<GiNaC::add>(e);
    double r = evaluate(e.op(0), symbols, values);
    for (std::size_t i = 1; i < e.nops(); ++i) {
      const double v = evaluate(e.op(i), symbols, values);
      r = sum ? r + v : r * v;
    }
    return r;
  }
  const double x = evaluate(e.op(0), symbols, values);
  if (GiNaC::is_a<GiNaC::power>(e)) {
    const auto& r = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
    return r == GiNaC::numeric(1, 2) ? std::sqrt(x) : std::pow(x, r.to_double());
  }
  switch (functionOf(e)) {
    case Function::Sin: return std::sin(x);
    case Function::Cos: return std::cos(x);
    case Function::Tan: return std::tan(x);
    case Function::Tanh: return std::tanh(x);
    case Function::Exp: return std::exp(x);
    case Function::Abs: return std::fabs(x);
  }
  throw std::logic_error("unreachable");
}

}  // namespace detail
}  // namespace obsctl::symbolic
