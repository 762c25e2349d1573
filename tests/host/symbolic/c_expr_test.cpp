// CExpr: the text it writes parses in C as the operation it records (a missing parenthesis
// is refused, not written), its value follows the double build's types (an operation on
// two float literals rounds to float), toCExpr's text is toC's; and the compiled form of
// evaluate() gives evaluate()'s doubles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include "symbolic/c_expr.hpp"
#include "test_support.hpp"

namespace obsctl::symbolic {
namespace {

using test::parse;

CExpr var(int slot) { return CExpr::variable("v[" + std::to_string(slot) + "]", slot); }
CExpr lit(const char* text) { return CExpr::floatLiteral(text); }

TEST(CExpr, RefusesTextCWouldReadDifferently) {
  const CExpr a = var(0), b = var(1), c = var(2);
  EXPECT_THROW((a + b) * c, std::logic_error);            // "v[0] + v[1] * v[2]"
  EXPECT_THROW(a - (b + c), std::logic_error);            // "v[0] - v[1] + v[2]"
  EXPECT_THROW(a / (b * c), std::logic_error);            // "v[0] / v[1] * v[2]"
  EXPECT_THROW(lit("-2.0f").negated(), std::logic_error);  // "--2.0f"
  EXPECT_THROW((a + b).negated(), std::logic_error);      // "-v[0] + v[1]"
  EXPECT_THROW(lit("2.0"), std::logic_error);             // not a float literal
  EXPECT_EQ(((a + b).parenthesised() * c).text(), "(v[0] + v[1]) * v[2]");
  EXPECT_EQ((a - (b + c).parenthesised()).text(), "v[0] - (v[1] + v[2])");
  EXPECT_EQ((a + b + c).text(), "v[0] + v[1] + v[2]");
  EXPECT_EQ((a.negated() * b).text(), "-v[0] * v[1]");
}

TEST(CExpr, ValuesFollowTheDoubleBuildsTypes) {
  const double slots[] = {0.1, 3.0};
  // Two float literals multiply in float; a literal and a variable in double.
  const CExpr twoPi = lit("2.0f") * lit("3.14159265f");
  EXPECT_EQ(CProgram(twoPi).evaluate(slots), static_cast<double>(2.0f * 3.14159265f));
  const CExpr third = lit("0.333333333f") * var(1);
  EXPECT_EQ(CProgram(third).evaluate(slots), static_cast<double>(0.333333333f) * 3.0);
  // ((0.1f * pi_f) in float) * x in double, as "(0.1f * 3.14159265f * v[0])" compiles.
  const CExpr mixed = (lit("0.1f") * lit("3.14159265f") * var(0)).parenthesised();
  EXPECT_EQ(CProgram(mixed).evaluate(slots), static_cast<double>(0.1f * 3.14159265f) * 0.1);
  EXPECT_EQ(CProgram(CExpr::call(CExpr::Function::Sin, var(1))).evaluate(slots), std::sin(3.0));
  EXPECT_EQ(CProgram(CExpr::pow(var(1), lit("5.0f"))).evaluate(slots), std::pow(3.0, 5.0));
  EXPECT_FALSE(CExpr::call(CExpr::Function::Sin, var(0)).foldsLibmCall());
  EXPECT_TRUE(CExpr::call(CExpr::Function::Sin, lit("1.0f")).foldsLibmCall());
  EXPECT_FALSE(CExpr::call(CExpr::Function::Sqrt, lit("2.0f")).foldsLibmCall());  // correctly rounded anywhere
}

TEST(CExpr, ToCExprWritesToCsText) {
  const CodegenOptions names{{"x[0]", "x[1]", "x[2]", "x[3]", "u[0]"}};
  std::vector<CExpr> vars;
  for (int k = 0; k < 5; ++k) vars.push_back(CExpr::variable(names.variableNames[static_cast<std::size_t>(k)], k));
  for (const char* text : {"3.33*sin(x3) - x1*x2", "x4/(1 + x1^2)", "-x1 - 1", "x1^-7 + sqrt(x2) - 1/sqrt(x3)",
                           "gamma*tanh(x1)*exp(-x2) + abs(x4) + pi*x3 + k*u1"}) {
    const Expression e = parse(text);
    EXPECT_EQ(e.toCExpr(vars).text(), e.toC(names)) << text;
  }
}

TEST(CompiledExpression, GivesEvaluatesDoubles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 2.0);
  for (const char* text : {"3.33*sin(x3) - x1*x2", "x4/(1 + x1^2) + x1^5", "sqrt(x1) + x2^1.5 - cos(2*x2)",
                           "gamma*tanh(x1)*exp(-x2) + abs(x4 - 1) + pi*x3 + k*u1", "tan(x1/3)"}) {
    const Expression e = parse(text);
    const CompiledExpression c = e.compiled();
    for (int trial = 0; trial < 50; ++trial) {
      const std::vector<double> v{u(rng), u(rng), u(rng), u(rng), u(rng)};
      const double a = e.evaluate(v), b = c(v.data());
      ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << text << ": " << a << " vs " << b;
    }
  }
}

}  // namespace
}  // namespace obsctl::symbolic
