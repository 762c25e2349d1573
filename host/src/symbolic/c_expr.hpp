// C source of a loop expression paired with what the host's double build of that source
// computes (OBSCTL_REAL_DOUBLE, common/obsctl_real.h: variables are double, literals are
// float, maths macros call libm's double functions). The generated header is written from
// the text; obsctl runs the loop in process from the value (codegen/double_loop.hpp), so the
// two come from one construction. Every operation checks that C reads the text it writes as
// the operation it records (precedence, associativity, no "--"): a caller that forgets a
// parenthesis gets std::logic_error, not a value that differs from the compiled one.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace obsctl::symbolic {

class CExpr {
 public:
  enum class Function { Sin, Cos, Tan, Tanh, Exp, Sqrt, Fabs };

  // A float literal as printed ("2.5f", "-1e-05f"): its value is the float a C compiler reads.
  static CExpr floatLiteral(const std::string& text);
  // An obsctl_real variable (double in this build), read from slot `slot` when evaluated.
  static CExpr variable(const std::string& text, int slot);
  // OBSCTL_SIN(arg) and the other maths macros; OBSCTL_POW(base, exponent).
  static CExpr call(Function f, const CExpr& arg);
  static CExpr pow(const CExpr& base, const CExpr& exponent);

  CExpr parenthesised() const;  // "(text)"
  CExpr negated() const;        // "-text"
  friend CExpr operator+(const CExpr& a, const CExpr& b);  // "a + b"
  friend CExpr operator-(const CExpr& a, const CExpr& b);  // "a - b"
  friend CExpr operator*(const CExpr& a, const CExpr& b);  // "a * b"
  friend CExpr operator/(const CExpr& a, const CExpr& b);  // "a / b"

  const std::string& text() const { return text_; }
  // A libm call on an argument without variables: a C compiler may fold it at build time
  // with its own (correctly rounded) arithmetic, which libm at run time need not match, so
  // a value holding one is not claimed to be the compiled one.
  bool foldsLibmCall() const;

  struct Node;

 private:
  enum class Level { Additive, Multiplicative, Unary, Primary };
  CExpr(std::string text, Level level, std::shared_ptr<const Node> node);
  static CExpr binary(const CExpr& a, const CExpr& b, char op);

  std::string text_;
  Level level_ = Level::Primary;
  std::shared_ptr<const Node> node_;

  friend class CProgram;
};

// A CExpr flattened for running many times: evaluate(slots) is the double build's value of
// the expression with variable k at slots[k], the same operations in the same order.
class CProgram {
 public:
  CProgram() = default;
  explicit CProgram(const CExpr& e);
  double evaluate(const double* slots) const;

 private:
  enum class Op : unsigned char { Literal, Slot, Neg, Add, Sub, Mul, Div, AddF, SubF, MulF, DivF,
                                  Sin, Cos, Tan, Tanh, Exp, Sqrt, Fabs, Pow };
  struct Step {
    Op op;
    int slot;
    double value;
  };
  void emit(const CExpr::Node& n);
  std::vector<Step> steps_;
  int depth_ = 0;  // stack entries the evaluation needs
};

}  // namespace obsctl::symbolic
