#include <ginac/ginac.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "test_support.hpp"

namespace obsctl::symbolic {
namespace {

using test::parse;

constexpr double kInf = std::numeric_limits<double>::infinity();
const Interval kReal{-kInf, kInf};
const std::vector<Interval> kWhole(5, kReal);

std::vector<Interval> box(std::size_t i, Interval x) {
  std::vector<Interval> b(5, Interval{0, 0});
  b[i] = x;
  return b;
}

TEST(Bound, TightOnTheRobotDerivatives) {
  const Interval d3 = parse("3.33*sin(x3)").derivative(2).bound(kWhole);
  EXPECT_LE(d3.lo, -3.33);
  EXPECT_GE(d3.hi, 3.33);
  EXPECT_NEAR(d3.lo, -3.33, 1e-12);
  EXPECT_NEAR(d3.hi, 3.33, 1e-12);
  const Interval d2 = parse("sin(2*x2)").derivative(1).bound(kWhole);
  EXPECT_NEAR(d2.lo, -2, 1e-12);
  EXPECT_NEAR(d2.hi, 2, 1e-12);
  EXPECT_LE(d2.lo, -2);
  EXPECT_GE(d2.hi, 2);
  const Interval d1 = parse("2*x1").bound(kWhole);
  EXPECT_EQ(d1.lo, -kInf);
  EXPECT_EQ(d1.hi, kInf);
  EXPECT_FALSE(d1.isFinite());
}

TEST(Bound, ConstantsAreExactOrOneUlpWide) {
  const Interval two = parse("2").bound(kWhole);
  EXPECT_TRUE(two.isPoint());
  EXPECT_EQ(two.lo, 2);
  // The double 0.1 lies above the decimal 0.1.
  const Interval tenth = parse("0.1").bound(kWhole);
  EXPECT_EQ(tenth.hi, 0.1);
  EXPECT_EQ(tenth.lo, std::nextafter(0.1, 0.0));
  const Interval third = parse("1/3").bound(kWhole);
  EXPECT_EQ(third.hi, std::nextafter(third.lo, 1.0));
  EXPECT_LE(third.lo, 1.0 / 3);
  EXPECT_GE(third.hi, 1.0 / 3);
  const Interval pi = parse("pi").bound(kWhole);
  EXPECT_LT(pi.lo, 3.14159265358979323846);
  EXPECT_GT(pi.hi, 3.14159265358979323846L);
  EXPECT_LE(pi.hi - pi.lo, 4 * DBL_EPSILON);
}

TEST(Bound, KnownRanges) {
  auto b = [](const std::string& text, Interval x) { return parse(text).bound(box(0, x)); };
  const double halfPi = std::acos(0.0);
  Interval r = b("sin(x1)", {0, halfPi});
  EXPECT_NEAR(r.lo, 0, 1e-15);
  EXPECT_EQ(r.hi, 1);
  r = b("cos(x1)", {0.1, 3.0});
  EXPECT_NEAR(r.lo, std::cos(3.0), 1e-14);
  EXPECT_NEAR(r.hi, std::cos(0.1), 1e-14);
  r = b("cos(x1)", {-1e300, -1e300 + 1e285});
  EXPECT_EQ(r.lo, -1);
  EXPECT_EQ(r.hi, 1);
  r = b("x1^2", {-1, 2});
  EXPECT_EQ(r.lo, 0);
  EXPECT_NEAR(r.hi, 4, 1e-14);
  r = b("x1^3", {-2, 1});
  EXPECT_NEAR(r.lo, -8, 1e-14);
  EXPECT_NEAR(r.hi, 1, 1e-14);
  r = b("x1^(-1)", {-1, 1});
  EXPECT_EQ(r.lo, -kInf);
  EXPECT_EQ(r.hi, kInf);
  r = b("x1^(-2)", {0, 2});
  EXPECT_NEAR(r.lo, 0.25, 1e-15);
  EXPECT_EQ(r.hi, kInf);
  r = b("sqrt(x1)", {-1, 4});
  EXPECT_EQ(r.lo, 0);
  EXPECT_NEAR(r.hi, 2, 1e-15);
  r = b("tan(x1)", {-1, 1});
  EXPECT_NEAR(r.lo, std::tan(-1.0), 1e-14);
  EXPECT_NEAR(r.hi, std::tan(1.0), 1e-14);
  r = b("tan(x1)", {1, 2});
  EXPECT_EQ(r.lo, -kInf);
  EXPECT_EQ(r.hi, kInf);
  r = b("exp(x1)", kReal);
  EXPECT_EQ(r.lo, 0);
  EXPECT_EQ(r.hi, kInf);
  r = b("tanh(x1)", kReal);
  EXPECT_EQ(r.lo, -1);
  EXPECT_EQ(r.hi, 1);
  r = b("1/(1 + x1^2)", kReal);
  EXPECT_EQ(r.lo, 0);
  EXPECT_EQ(r.hi, 1);
  r = b("abs(x1 - 1)", {-2, 3});
  EXPECT_EQ(r.lo, 0);
  EXPECT_NEAR(r.hi, 3, 1e-15);
  // d/dx abs(x) = x/abs(x) is a sign, not unbounded near 0.
  r = parse("abs(x1)").derivative(0).bound(box(0, kReal));
  EXPECT_EQ(r.lo, -1);
  EXPECT_EQ(r.hi, 1);
  r = parse("abs(sin(x1))").derivative(0).bound(box(0, kReal));
  EXPECT_EQ(r.lo, -1);
  EXPECT_EQ(r.hi, 1);
  r = parse("tanh(x1)").derivative(0).bound(box(0, kReal));
  EXPECT_EQ(r.lo, 0);
  EXPECT_EQ(r.hi, 1);
}

TEST(Bound, EmptyDomainAndBadBoxesAreErrors) {
  EXPECT_THROW(parse("sqrt(x1)").bound(box(0, {-2, -1})), ExpressionError);
  EXPECT_THROW(parse("1/x1").bound(box(0, {0, 0})), ExpressionError);
  EXPECT_THROW(parse("x1^(-1/2)").bound(box(0, {-1, 0})), ExpressionError);
  EXPECT_THROW(parse("x1").bound({kReal}), std::invalid_argument);
  EXPECT_THROW(parse("x1").bound(box(0, {1, 0})), std::invalid_argument);
  EXPECT_THROW(parse("x1").bound(box(0, {std::nan(""), 0})), std::invalid_argument);
  EXPECT_THROW(parse("x1").bound(box(0, {kInf, kInf})), std::invalid_argument);
}

// GiNaC's numeric(double) is a double-precision float, and CLN rounds mixed-precision
// arithmetic to the lower precision; a rational keeps the reference at full precision.
GiNaC::numeric exact(double v) {
  if (v == 0) return 0;
  int exponent = 0;
  const double mantissa = std::frexp(v, &exponent);
  return GiNaC::numeric(static_cast<long>(std::ldexp(mantissa, 53))) * GiNaC::numeric(2).power(exponent - 53);
}

// Soundness: every value the expression takes on the box lies in the enclosure. Up to 1e8
// the reference value comes from GiNaC at 60 digits, independent of the code under test, so
// rounding in a double evaluation can neither hide nor fake a failure. CLN's transcendental
// functions go wrong beyond about 1e19 (sin(-1e165) = 0, tanh(-1e165) = 0), so larger
// points are checked against the double evaluation, allowing for its rounding.
class Reference {
 public:
  explicit Reference(const Expression& e) : e_(e) {
    GiNaC::Digits = 60;
    GiNaC::symtab table;
    for (const char* name : {"x1", "x2", "x3", "x4", "u1"}) {
      symbols_.emplace_back(name);
      table[name] = symbols_.back();
    }
    table["pi"] = GiNaC::Pi;
    ex_ = GiNaC::parser(table, true)(e.toString());
  }

  // False where the expression is undefined (outside the domain, at a pole).
  bool inside(const std::vector<double>& x, const Interval& r, std::string& value) const {
    if (std::all_of(x.begin(), x.end(), [](double v) { return std::fabs(v) <= 1e8; })) {
      GiNaC::numeric v;
      if (!precise(x, v)) return true;
      std::ostringstream text;
      text << v;
      value = text.str();
      return (!std::isfinite(r.lo) || v.compare(exact(r.lo)) >= 0) &&
             (!std::isfinite(r.hi) || v.compare(exact(r.hi)) <= 0);
    }
    const double v = e_.evaluate(x);
    value = std::to_string(v);
    const double slack = 1e-12 * std::fabs(v);
    return std::isnan(v) || (v >= r.lo - slack && v <= r.hi + slack);
  }

 private:
  bool precise(const std::vector<double>& x, GiNaC::numeric& out) const {
    GiNaC::exmap at;
    for (std::size_t i = 0; i < x.size(); ++i) at[symbols_[i]] = exact(x[i]);
    try {
      const GiNaC::ex v = ex_.subs(at).evalf();
      if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real()) return false;
      out = GiNaC::ex_to<GiNaC::numeric>(v);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  }

  const Expression& e_;
  std::vector<GiNaC::realsymbol> symbols_;
  GiNaC::ex ex_;
};

double sample(std::mt19937_64& rng, const Interval& x) {
  std::uniform_real_distribution<double> unit(0, 1);
  const double u = unit(rng);
  if (u < 0.05 && std::isfinite(x.lo)) return x.lo;
  if (u < 0.10 && std::isfinite(x.hi)) return x.hi;
  if (x.isFinite() && x.hi - x.lo < 1e6) return std::min(x.hi, x.lo + (x.hi - x.lo) * unit(rng));
  // Log-uniform magnitudes reach both the large and the small values of a huge box.
  const double top = std::log10(std::min(1e300, std::max(std::fabs(x.lo), std::fabs(x.hi))));
  const double magnitude = std::pow(10.0, -3 + (top + 3) * unit(rng));
  const double v = unit(rng) < 0.5 ? -magnitude : magnitude;
  return std::clamp(v, x.lo, x.hi);
}

std::vector<std::vector<Interval>> testBoxes(std::mt19937_64& rng) {
  std::vector<std::vector<Interval>> boxes;
  for (const Interval& x : {Interval{0.3, 0.4}, Interval{-1, 1}, Interval{-10, 10}, Interval{-1e6, 1e6},
                            Interval{-1e300, 1e300}, kReal, Interval{0, kInf}, Interval{-kInf, -2},
                            Interval{1.5, 1.5}}) {
    boxes.emplace_back(5, x);
  }
  // Random narrow boxes, where endpoint analysis (not the whole-period shortcut) decides.
  std::uniform_real_distribution<double> unit(0, 1);
  for (int k = 0; k < 8; ++k) {
    std::vector<Interval> b;
    for (int i = 0; i < 5; ++i) {
      const double centre = (unit(rng) - 0.5) * std::pow(10.0, 4 * unit(rng));
      const double width = std::pow(10.0, -3 + 4 * unit(rng));
      b.push_back({centre - width, centre + width});
    }
    boxes.push_back(b);
  }
  return boxes;
}

const char* const kSoundnessCases[] = {
    "3.33*sin(x3)", "2*cos(2*x2)", "sin(2*x2)", "x1^2 - 3*x1*x2 + x2^3", "sqrt(abs(x1)) + tanh(x2)",
    "exp(-x1^2)*cos(x2)", "tan(x1)", "1/(1 + x1^2)", "x1^(-2)", "x1^(-3) + x2^(-1)", "x1^(1/3)",
    "x2^(-1/2)", "abs(x1 - x2)/(1 + abs(x2))", "sin(x1)*cos(x2) + 0.1*x1", "x1*abs(x1)", "abs(sin(x1))",
    "exp(x1) - exp(x2)", "cos(x1)^2 + sin(x1)^2", "tanh(3*x1 - x2)*x4", "sin(pi*x1/2)", "x1^5 - x4^4",
    "(x1 + x2)^2/(1 + x3^2)", "gamma*sin(x3) + k*u1", "x3^(2/3)*cos(x3)", "1e-05*x1 + 1/3",
};

TEST(Bound, SoundOnRandomSamples) {
  std::mt19937_64 rng(2024);
  const auto boxes = testBoxes(rng);
  int checked = 0;
  for (const char* text : kSoundnessCases) {
    std::vector<Expression> expressions{parse(text)};
    for (std::size_t i = 0; i < 5; ++i) {
      if (expressions[0].dependsOn(i)) expressions.push_back(expressions[0].derivative(i));
    }
    for (const Expression& e : expressions) {
      const Reference reference(e);
      for (const auto& b : boxes) {
        Interval r{};
        try {
          r = e.bound(b);
        } catch (const ExpressionError&) {
          continue;  // undefined on the whole box; checked separately
        }
        ASSERT_FALSE(std::isnan(r.lo) || std::isnan(r.hi)) << e.toString();
        ASSERT_LE(r.lo, r.hi) << e.toString();
        for (int s = 0; s < 60; ++s) {
          std::vector<double> x(5);
          for (std::size_t i = 0; i < 5; ++i) x[i] = sample(rng, b[i]);
          std::string value;
          ++checked;
          ASSERT_TRUE(reference.inside(x, r, value))
              << e.toString() << " at x1=" << x[0] << " x2=" << x[1] << " x3=" << x[2] << " x4=" << x[3]
              << " u1=" << x[4] << ": " << value << " outside [" << r.lo << ", " << r.hi << "]";
        }
      }
    }
  }
  EXPECT_GT(checked, 20000);
}

}  // namespace
}  // namespace obsctl::symbolic
