// Internals shared by the files of the symbolic module; not part of its interface.
#pragma once

#include <ginac/ginac.h>

#include <cstddef>
#include <string>
#include <vector>

#include "symbolic/c_expr.hpp"
#include "symbolic/expression.hpp"

namespace obsctl::symbolic::detail {

// Variables by index. Real symbols, so that GiNaC simplifies conjugate(x) and abs(x)^2
// the way real arithmetic does and differentiates abs(u) to u*u'/abs(u).
using Symbols = std::vector<GiNaC::realsymbol>;

// This double is below pi by less than one ulp.
constexpr double kPi = 3.141592653589793238462643383279502884;

enum class Function { Sin, Cos, Tan, Tanh, Exp, Abs };

GiNaC::ex parseText(const std::string& text, const SymbolTable& table, Symbols& symbols);
// Throws ExpressionError unless e is built from the pieces bound(), evaluate() and toC()
// understand and every constant part of it is a finite real double.
void checkSupported(const GiNaC::ex& e, const Symbols& symbols);

std::size_t indexOf(const GiNaC::ex& symbol, const Symbols& symbols);
bool hasVariable(const GiNaC::ex& e, const Symbols& symbols);
Function functionOf(const GiNaC::ex& e);

// The exact value of a double, and of a decimal literal such as "3.33" or "1e-05".
GiNaC::numeric exactValue(double value);
GiNaC::numeric decimalValue(const std::string& literal);

double evaluate(const GiNaC::ex& e, const Symbols& symbols, const std::vector<double>& values);
Interval bound(const GiNaC::ex& e, const Symbols& symbols, const std::vector<Interval>& box);
// C source when cNames is given, otherwise the human-readable form that parse() reads back.
std::string print(const GiNaC::ex& e, const Symbols& symbols,
                  const std::vector<std::string>* cNames);
// The C source with its double-build value, variables given one per symbol.
CExpr printC(const GiNaC::ex& e, const Symbols& symbols, const std::vector<CExpr>& variables);

}  // namespace obsctl::symbolic::detail

namespace obsctl::symbolic {
struct Expression::Impl {
  GiNaC::ex ex;
  detail::Symbols symbols;
};
}  // namespace obsctl::symbolic
