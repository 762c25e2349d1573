// Plant expressions (f_i, g_i) parsed by GiNaC: derivatives, sound interval bounds, C code.
#pragma once

#include <memory>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "symbolic/c_expr.hpp"

namespace obsctl::symbolic {

// Thrown for text that is not a valid expression over the known symbols. The message is
// the reason only ("unknown symbol 'q'"); the caller adds the file and field.
class ExpressionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A closed interval of reals; lo may be -inf and hi +inf.
struct Interval {
  double lo;
  double hi;
  bool isFinite() const;
  bool isPoint() const { return lo == hi; }
};

// The symbols an expression may use: variables by name in a fixed order (x1..xn then
// u1..um), and named parameters that are replaced by their numeric value when parsing.
struct SymbolTable {
  std::vector<std::string> variables;
  std::map<std::string, double> parameters;
};

// How toC() spells variables: variable k of the table becomes prefixes[k] (for example
// "x[0]" or "u[1]").
struct CodegenOptions {
  std::vector<std::string> variableNames;
};

// One term of a plant expression in the form the fixed-point loop computes:
// coefficient * v, coefficient * sin(frequency * v) or coefficient * cos(frequency * v),
// v the variable of that index.
struct SineTerm {
  enum class Kind { Linear, Sin, Cos };
  Kind kind = Kind::Linear;
  double coefficient = 0.0;
  double frequency = 0.0;  // unused for Linear
  std::size_t variable = 0;
};

class Expression;

// Expression::evaluate flattened once for running many times: the same operations in the
// same order, so the same doubles, without walking the symbolic tree at every call.
class CompiledExpression {
 public:
  // Values by variable index, as many as the expression's table has.
  double operator()(const double* values) const;

 private:
  friend class Expression;
  enum class Op : unsigned char { Constant, Variable, Add, Mul, Sqrt, Pow, Sin, Cos, Tan, Tanh, Exp, Abs };
  struct Step {
    Op op;
    int index;     // Variable: the variable; Add, Mul: how many operands
    double value;  // Constant; Pow: the exponent
  };
  std::vector<Step> steps_;
};

class Expression {
 public:
  // Functions: sin cos tan tanh exp sqrt abs; operators + - * / ^; numeric constants.
  // Numbers (and parameters, by their shortest decimal) are exact decimals; pi is the
  // constant unless the table defines that name; exponents must be numbers; a sign after an
  // operator binds as in C (2*-x1 + 3 is 2*(-x1) + 3).
  static Expression parse(const std::string& text, const SymbolTable& table);

  // Throws ExpressionError if a coefficient leaves the double range.
  Expression derivative(std::size_t variableIndex) const;
  bool dependsOn(std::size_t variableIndex) const;
  bool isConstant() const;  // depends on no variable

  // Values by variable index; none are needed for a constant expression.
  double evaluate(const std::vector<double>& values) const;
  CompiledExpression compiled() const;
  // A sound enclosure of the expression's range over the box (one interval per variable):
  // every value the expression takes on the box lies inside the result. Points where it is
  // undefined (sqrt of a negative) are left out; throws ExpressionError if that is all of
  // the box, std::invalid_argument for a box of the wrong size or a non-interval.
  Interval bound(const std::vector<Interval>& box) const;

  // C11 source for the expression, valid for float and double builds: numbers are printed
  // with 9 significant digits and an 'f' suffix; functions go through the macros
  // OBSCTL_SIN, OBSCTL_COS, OBSCTL_TAN, OBSCTL_TANH, OBSCTL_EXP, OBSCTL_SQRT, OBSCTL_FABS,
  // OBSCTL_POW; small integer powers are written as products.
  std::string toC(const CodegenOptions& options) const;
  // The same C source as a CExpr, variable k of the table spelled and read as variables[k]:
  // toC's text with the value the host's double build computes from it.
  CExpr toCExpr(const std::vector<CExpr>& variables) const;
  std::string toString() const;

  // The expression as a sum of SineTerms (after expansion; 0 is the empty sum), or nothing
  // when it is not of that form (a product of variables, tanh, a constant offset...).
  std::optional<std::vector<SineTerm>> sineTerms() const;

  Expression(const Expression&);
  Expression& operator=(const Expression&);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

 private:
  struct Impl;
  explicit Expression(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace obsctl::symbolic
