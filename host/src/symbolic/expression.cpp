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

Interval Expression::bound(const std::vector<Interval>& box) const {
  return detail::bound(impl_->ex, impl_->symbols, box);
}

std::string Expression::toC(const CodegenOptions& options) const {
  return detail::print(impl_->ex, impl_->symbols, &options.variableNames);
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
