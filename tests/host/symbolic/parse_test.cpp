#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_support.hpp"

namespace obsctl::symbolic {
namespace {

using test::parse;
using test::robotTable;

std::string reason(const std::string& text, const SymbolTable& table = robotTable()) {
  try {
    Expression::parse(text, table);
  } catch (const ExpressionError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Parse, ErrorsNameTheOffendingText) {
  EXPECT_EQ(reason("q*x1"), "unknown symbol 'q'");
  EXPECT_EQ(reason("log(x1)"), "unknown function 'log'");
  EXPECT_EQ(reason("x1 +"), "syntax error: unexpected end of expression");
  EXPECT_EQ(reason("x1 + * 2"), "syntax error: unexpected token, got: \"*\"");
  EXPECT_EQ(reason("x1 3"), "missing operator between 'x1' and '3'");
  EXPECT_EQ(reason("sin(x1) x2"), "missing operator between ')' and 'x2'");
  EXPECT_EQ(reason("2x1"), "malformed number '2x1'");
  EXPECT_EQ(reason("1.2.3"), "malformed number '1.2.3'");
  EXPECT_EQ(reason("sin(x1, x2)"), "'sin' takes one argument");
  EXPECT_EQ(reason("sin()"), "'sin' takes one argument");
  EXPECT_EQ(reason("(x1"), "missing ')'");
  EXPECT_EQ(reason("x1)"), "unbalanced ')'");
  EXPECT_EQ(reason("x1, x2"), "unexpected ','");
  EXPECT_EQ(reason("x1 == 2"), "unexpected character '='");
  EXPECT_EQ(reason("{x1}"), "unexpected character '{'");
  EXPECT_EQ(reason(""), "empty expression");
  EXPECT_EQ(reason("  "), "empty expression");
  EXPECT_EQ(reason("x1^2^3"), "'a^b^c' is ambiguous: add parentheses");
}

TEST(Parse, RejectsWhatBoundsAndCodeCannotHandle) {
  EXPECT_EQ(reason("1/0"), "division by zero");
  EXPECT_EQ(reason("x1/(x2 - x2)"), "division by zero");
  EXPECT_EQ(reason("tan(pi/2)"), "not finite: tan_eval(): simple pole");
  EXPECT_EQ(reason("sqrt(-2)"), "'sqrt(-2)' is not a finite real number");
  EXPECT_EQ(reason("x1*(-8)^(1/3)"), "'(-8)^(1/3)' is not a finite real number");
  EXPECT_EQ(reason("exp(1000)"), "'exp(1000)' is not a finite real number");
  EXPECT_EQ(reason("1e400"), "number '1e400' is out of range");
  EXPECT_EQ(reason("1e99999"), "number '1e99999' is out of range");
  EXPECT_EQ(reason("2^x1"), "exponent must be a number in '2^x1' (use exp for variable exponents)");
  EXPECT_EQ(reason("x1^x2"), "exponent must be a number in 'x1^x2' (use exp for variable exponents)");
  EXPECT_EQ(reason("x1^pi"), "exponent must be a number in 'x1^pi' (use exp for variable exponents)");
  EXPECT_EQ(reason("x1^2000000"), "exponent in 'x1^2000000' is too large");
  // GiNaC's own literals are not part of the language.
  EXPECT_EQ(reason("Pi"), "unknown symbol 'Pi'");
  EXPECT_EQ(reason("I*x1"), "unknown symbol 'I'");
  EXPECT_EQ(reason("Euler"), "unknown symbol 'Euler'");
}

TEST(Parse, ChecksTheTable) {
  EXPECT_EQ(reason("x1", {{"x1", "x1"}, {}}), "symbol 'x1' is defined twice");
  EXPECT_EQ(reason("x1", {{"x1"}, {{"x1", 1.0}}}), "symbol 'x1' is defined twice");
  EXPECT_EQ(reason("x1", {{"x1", "Pi"}, {}}), "symbol name 'Pi' is reserved");
  const SymbolTable withNan{{"x1"}, {{"bad", std::nan("")}}};
  EXPECT_EQ(reason("bad*x1", withNan), "parameter 'bad' is not finite");
  EXPECT_NO_THROW(Expression::parse("x1", withNan));  // unused, so harmless
}

TEST(Parse, SubstitutesParameters) {
  const Expression e = parse("gamma*sin(x3) + k");
  EXPECT_FALSE(e.dependsOn(0));
  EXPECT_TRUE(e.dependsOn(2));
  EXPECT_DOUBLE_EQ(e.evaluate({0, 0, 0.7, 0, 0}), 3.33 * std::sin(0.7) - 0.25);
  // A parameter means the decimal the spec file gave, exactly like the same literal.
  EXPECT_EQ(e.toString(), "3.33*sin(x3) - 0.25");
  EXPECT_EQ(parse("gamma - 3.33").toString(), "0");
  EXPECT_TRUE(parse("gamma*k").isConstant());
  EXPECT_DOUBLE_EQ(parse("gamma*k").evaluate({0, 0, 0, 0, 0}), 3.33 * -0.25);
}

TEST(Parse, NumbersAreExactDecimals) {
  // Binary floats would leave 0.1*3 - 0.3 as a tiny nonzero constant.
  EXPECT_EQ(parse("0.1*3 - 0.3").toString(), "0");
  EXPECT_EQ(parse("1e-5*x1").toString(), "1e-05*x1");
  EXPECT_EQ(parse(".5*x1 + 2.*x2 + 1.5E2").toString(), "0.5*x1 + 2*x2 + 150");
  EXPECT_EQ(parse("x1/3").toString(), "1/3*x1");
}

TEST(Parse, SignsAfterAnOperatorBindTightly) {
  // GiNaC alone reads 2*-x1 + 3 as 2*(-x1 + 3).
  const std::vector<double> at{0.3, 0.7, -1.1, 0.4, 2.0};
  const double x1 = at[0], x2 = at[1];
  auto value = [&](const std::string& text) { return parse(text).evaluate(at); };
  EXPECT_DOUBLE_EQ(value("2*-x1 + 3"), 2 * -x1 + 3);
  EXPECT_DOUBLE_EQ(value("x1 - -x2 + 1"), x1 + x2 + 1);
  EXPECT_DOUBLE_EQ(value("x1/-2 + 1"), x1 / -2 + 1);
  EXPECT_DOUBLE_EQ(value("x1^-2 + 1"), 1 / (x1 * x1) + 1);
  EXPECT_DOUBLE_EQ(value("2^-1*x1"), x1 / 2);
  EXPECT_DOUBLE_EQ(value("2*-x1^2 + 1"), -2 * x1 * x1 + 1);
  EXPECT_DOUBLE_EQ(value("x2*-sin(x1)^2 - 1"), -x2 * std::sin(x1) * std::sin(x1) - 1);
  EXPECT_DOUBLE_EQ(value("x2*-(x1 + 1)^-2 - 1"), -x2 / ((x1 + 1) * (x1 + 1)) - 1);
  EXPECT_DOUBLE_EQ(value("x2 * - - x1 + 1"), x2 * x1 + 1);
  EXPECT_DOUBLE_EQ(value("-x1^2 + 1"), -x1 * x1 + 1);
  EXPECT_DOUBLE_EQ(value("-(x1 - 1)*x2 + 1"), -(x1 - 1) * x2 + 1);
}

TEST(Parse, PiIsAConstantUnlessTheTableDefinesIt) {
  const Expression e = parse("pi");
  EXPECT_TRUE(e.isConstant());
  EXPECT_DOUBLE_EQ(e.evaluate({0, 0, 0, 0, 0}), std::acos(-1.0));
  EXPECT_EQ(parse("sin(pi/6)").toString(), "0.5");
  const Expression shadowed = Expression::parse("pi", {{"pi"}, {}});
  EXPECT_TRUE(shadowed.dependsOn(0));
}

TEST(Parse, ToStringReadsBack) {
  for (const char* text : {"3.33*sin(x3) - x1*x2", "-x1^2 + 1/(1 + x2^2)", "sqrt(abs(x1))*exp(-x2/7)",
                           "(x1 + x2)^(-3/2)", "tanh(2*x4)^3 - 1e-07*u1", "pi*cos(x1)^2", "x1^(1/3)"}) {
    const Expression e = parse(text);
    const Expression again = parse(e.toString());
    EXPECT_EQ(again.toString(), e.toString()) << text;
    const std::vector<double> at{0.3, 0.7, -1.1, 0.4, 2.0};
    EXPECT_DOUBLE_EQ(again.evaluate(at), e.evaluate(at)) << text;
  }
}

TEST(Derivative, KnownFunctions) {
  auto d = [](const std::string& text, std::size_t i = 0) { return parse(text).derivative(i).toString(); };
  EXPECT_EQ(d("3.33*sin(x3)", 2), "3.33*cos(x3)");
  EXPECT_EQ(d("sin(2*x2)", 1), "2*cos(2*x2)");
  EXPECT_EQ(d("cos(2*x1)"), "-2*sin(2*x1)");
  EXPECT_EQ(d("tan(x1)"), "tan(x1)^2 + 1");
  EXPECT_EQ(d("tanh(x1)"), "-tanh(x1)^2 + 1");
  EXPECT_EQ(d("exp(3*x1)"), "3*exp(3*x1)");
  EXPECT_EQ(d("sqrt(x1)"), "0.5*x1^(-0.5)");
  EXPECT_EQ(d("abs(x1)"), "abs(x1)^(-1)*x1");
  EXPECT_EQ(d("x1^3*x2"), "3*x1^2*x2");
  EXPECT_EQ(d("x1^3*x2", 1), "x1^3");
  EXPECT_EQ(d("2*x1 + u1", 4), "1");
  EXPECT_TRUE(parse("2*x1").derivative(0).isConstant());
  EXPECT_THROW(parse("x1").derivative(5), std::out_of_range);
}

TEST(Derivative, MatchesFiniteDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(0.2, 1.5);
  for (const char* text : {"3.33*sin(x3)*x4", "tanh(x1*x2) - exp(-x3^2)", "sqrt(x1 + x2^2)/(1 + abs(x3))",
                           "tan(x1/2)*cos(x2)", "x1^(-1/3)*u1", "abs(sin(x1) - 2)*x2^4"}) {
    const Expression e = parse(text);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> x(5);
      for (double& v : x) v = coordinate(rng);
      for (std::size_t i = 0; i < 5; ++i) {
        const double h = 1e-6;
        std::vector<double> plus = x, minus = x;
        plus[i] += h;
        minus[i] -= h;
        const double numeric = (e.evaluate(plus) - e.evaluate(minus)) / (2 * h);
        const double exact = e.derivative(i).evaluate(x);
        EXPECT_NEAR(exact, numeric, 1e-6 * (1 + std::fabs(exact))) << text << " d/dx" << i + 1;
        EXPECT_EQ(e.dependsOn(i), e.derivative(i).toString() != "0") << text;
      }
    }
  }
}

TEST(Evaluate, ChecksItsInput) {
  EXPECT_THROW(parse("x1").evaluate({1.0}), std::invalid_argument);
  EXPECT_THROW(parse("x1").evaluate({}), std::invalid_argument);
  EXPECT_DOUBLE_EQ(parse("2*x1").derivative(0).evaluate({}), 2.0);
  EXPECT_TRUE(std::isnan(parse("sqrt(x1)").evaluate({-1, 0, 0, 0, 0})));
}

TEST(Expression, CopiesAndMovesKeepTheValue) {
  Expression a = parse("x1 + 1");
  Expression b = a;
  Expression c = std::move(a);
  a = b;
  b = parse("x2");
  EXPECT_EQ(a.toString(), "x1 + 1");
  EXPECT_EQ(b.toString(), "x2");
  EXPECT_EQ(c.toString(), "x1 + 1");
}

}  // namespace
}  // namespace obsctl::symbolic
