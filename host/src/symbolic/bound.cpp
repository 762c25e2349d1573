// Interval enclosure by a walk over the GiNaC tree. Every endpoint computed in floating
// point is moved outward (nextafter) by at least the operation's worst error, so the result
// contains the exact real range, not just the range of a double evaluation.
//
// Infinite endpoints stand for "unbounded", never for an attained value; that is why an
// endpoint product with a zero factor is 0 even when the other factor is infinite.

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>

#include "symbolic/detail.hpp"

namespace obsctl::symbolic::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2 * kPi;
// glibc documents at most 2 ulp for sin cos tan tanh exp pow on x86_64 and aarch64; the
// extra margin costs nothing measurable.
constexpr int kLibmUlps = 4;

double down(double x, int ulps = 1) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, -kInf);
  return x;
}

double up(double x, int ulps = 1) {
  for (int i = 0; i < ulps; ++i) x = std::nextafter(x, kInf);
  return x;
}

// Sums and products that involve a zero or an infinity are exact, and so are products by
// +-1 and sums that round to zero (a + b == 0 in floating point only when b == -a).
double addDown(double a, double b) {
  if (a == 0 || std::isinf(b)) return b;
  if (b == 0 || std::isinf(a)) return a;
  const double s = a + b;
  return s == 0 ? s : down(s);
}

double addUp(double a, double b) {
  if (a == 0 || std::isinf(b)) return b;
  if (b == 0 || std::isinf(a)) return a;
  const double s = a + b;
  return s == 0 ? s : up(s);
}

double mulDown(double a, double b) {
  if (a == 0 || b == 0) return 0;
  if (std::fabs(a) == 1 || std::fabs(b) == 1) return a * b;
  const double p = a * b;
  return std::isinf(a) || std::isinf(b) ? p : down(p);
}

double mulUp(double a, double b) {
  if (a == 0 || b == 0) return 0;
  if (std::fabs(a) == 1 || std::fabs(b) == 1) return a * b;
  const double p = a * b;
  return std::isinf(a) || std::isinf(b) ? p : up(p);
}

Interval add(const Interval& a, const Interval& b) {
  return {addDown(a.lo, b.lo), addUp(a.hi, b.hi)};
}

Interval mul(const Interval& a, const Interval& b) {
  return {std::min({mulDown(a.lo, b.lo), mulDown(a.lo, b.hi), mulDown(a.hi, b.lo), mulDown(a.hi, b.hi)}),
          std::max({mulUp(a.lo, b.lo), mulUp(a.lo, b.hi), mulUp(a.hi, b.lo), mulUp(a.hi, b.hi)})};
}

// The tightest pair of doubles around an exact rational, found by exact comparison so that
// it does not depend on how GiNaC rounds to double.
Interval enclose(const GiNaC::numeric& v) {
  const double d = v.to_double();
  if (std::isinf(d)) return d > 0 ? Interval{DBL_MAX, kInf} : Interval{-kInf, -DBL_MAX};
  double lo = d;
  double hi = d;
  while (std::isfinite(lo) && exactValue(lo).compare(v) > 0) lo = std::nextafter(lo, -kInf);
  while (std::isfinite(hi) && exactValue(hi).compare(v) < 0) hi = std::nextafter(hi, kInf);
  return {lo, hi};
}

// Whether [a, b] may contain a point (k + phase) * period for an integer k. The pad covers
// the rounding of a / period (relative error ~3e-16) with three orders to spare; a wrong
// "yes" only costs tightness, and only when an endpoint is that close to the extremum.
bool mayContain(double a, double b, double period, double phase) {
  const double ta = a / period - phase;
  const double tb = b / period - phase;
  const double pad = 1e-12 * std::max({1.0, std::fabs(ta), std::fabs(tb)});
  return std::floor(tb + pad) >= std::ceil(ta - pad);
}

// sin and cos: monotone between critical points, so the range is the endpoint values plus
// whichever extremum lies inside.
Interval periodic(const Interval& x, double (*f)(double), double maxPhase, double minPhase) {
  if (!x.isFinite() || x.hi - x.lo >= kTwoPi) return {-1, 1};
  const double fa = f(x.lo);
  const double fb = f(x.hi);
  Interval r{std::max(-1.0, down(std::min(fa, fb), kLibmUlps)),
             std::min(1.0, up(std::max(fa, fb), kLibmUlps))};
  if (mayContain(x.lo, x.hi, kTwoPi, maxPhase)) r.hi = 1;
  if (mayContain(x.lo, x.hi, kTwoPi, minPhase)) r.lo = -1;
  return r;
}

Interval tangent(const Interval& x) {
  if (!x.isFinite() || x.hi - x.lo >= kPi || mayContain(x.lo, x.hi, kPi, 0.5)) return {-kInf, kInf};
  return {down(std::tan(x.lo), kLibmUlps), up(std::tan(x.hi), kLibmUlps)};
}

Interval exponential(const Interval& x) {
  return {std::max(0.0, down(std::exp(x.lo), kLibmUlps)), up(std::exp(x.hi), kLibmUlps)};
}

Interval hyperbolicTangent(const Interval& x) {
  return {std::max(-1.0, down(std::tanh(x.lo), kLibmUlps)), std::min(1.0, up(std::tanh(x.hi), kLibmUlps))};
}

Interval absolute(const Interval& x) {
  if (x.lo >= 0) return x;
  if (x.hi <= 0) return {-x.hi, -x.lo};
  return {0, std::max(-x.lo, x.hi)};
}

// Widens the value of x^e by its worst error; pow of 0, +-1 or an infinity is exact (x = -1
// only comes with integer e).
void widenPower(double x, double e, Interval& r) {
  const bool exact = x == 0 || std::fabs(x) == 1 || std::isinf(x);
  const double v = e == 0.5 ? std::sqrt(x) : std::pow(x, e);
  // sqrt is correctly rounded.
  const int ulps = exact ? 0 : e == 0.5 ? 1 : kLibmUlps;
  r.lo = std::min(r.lo, down(v, ulps));
  r.hi = std::max(r.hi, up(v, ulps));
}

// x^r for rational r. On each side of 0, x^r is monotone in x, and for x >= 0 also in r,
// so the range over a side is spanned by its endpoints (with signed zeros, pow gives the
// right limits: pow(-0, -1) = -inf). Non-integer powers are defined for x >= 0 only,
// negative powers not at 0. Returns false when no point of x is in the domain.
bool powerRange(const Interval& x, const GiNaC::numeric& r, Interval& result) {
  const Interval e = enclose(r);
  const bool integer = r.is_integer();
  const bool negative = r.is_negative();
  struct Side {
    double lo, hi;
  };
  std::vector<Side> sides;
  if (integer && x.lo < 0) sides.push_back({x.lo, x.hi < 0 ? x.hi : -0.0});
  if (x.hi > 0 || (x.hi == 0 && !negative && (!integer || x.lo == 0))) {
    sides.push_back({x.lo > 0 ? x.lo : 0.0, x.hi});
  }
  if (sides.empty()) return false;
  result = {kInf, -kInf};
  for (const Side& s : sides) {
    for (const double exponent : {e.lo, e.hi}) {
      widenPower(s.lo, exponent, result);
      widenPower(s.hi, exponent, result);
    }
  }
  return true;
}

class Bounder {
 public:
  Bounder(const Symbols& symbols, const std::vector<Interval>& box) : symbols_(symbols), box_(box) {}

  Interval operator()(const GiNaC::ex& e) const {
    if (GiNaC::is_a<GiNaC::numeric>(e)) return enclose(GiNaC::ex_to<GiNaC::numeric>(e));
    if (GiNaC::is_a<GiNaC::symbol>(e)) return box_[indexOf(e, symbols_)];
    if (GiNaC::is_a<GiNaC::constant>(e)) return {down(kPi), up(kPi)};
    if (GiNaC::is_a<GiNaC::add>(e)) {
      Interval r = (*this)(e.op(0));
      for (std::size_t i = 1; i < e.nops(); ++i) r = add(r, (*this)(e.op(i)));
      return r;
    }
    if (GiNaC::is_a<GiNaC::mul>(e)) return product(e);
    if (GiNaC::is_a<GiNaC::power>(e)) return power(e, (*this)(e.op(0)), GiNaC::ex_to<GiNaC::numeric>(e.op(1)));
    const Interval x = (*this)(e.op(0));
    switch (functionOf(e)) {
      case Function::Sin: return periodic(x, [](double v) { return std::sin(v); }, 0.25, 0.75);
      case Function::Cos: return periodic(x, [](double v) { return std::cos(v); }, 0.0, 0.5);
      case Function::Tan: return tangent(x);
      case Function::Tanh: return hyperbolicTangent(x);
      case Function::Exp: return exponential(x);
      case Function::Abs: return absolute(x);
    }
    throw std::logic_error("unreachable");
  }

 private:
  Interval power(const GiNaC::ex& e, const Interval& base, const GiNaC::numeric& r) const {
    Interval result{};
    if (!powerRange(base, r, result)) {
      throw ExpressionError("'" + print(e, symbols_, nullptr) + "' is undefined on the whole box");
    }
    return result;
  }

  // GiNaC differentiates abs(u) to u*u'/abs(u). Bounded factor by factor, u/abs(u) would be
  // unbounded near u = 0, although it is sign(u); so u^m/abs(u) is bounded as sign(u)*u^(m-1).
  Interval product(const GiNaC::ex& e) const {
    std::vector<bool> used(e.nops(), false);
    Interval r{1, 1};
    for (std::size_t i = 0; i < e.nops(); ++i) {
      const GiNaC::ex& f = e.op(i);
      if (used[i] || !isInverseAbs(f)) continue;
      const GiNaC::ex& u = f.op(0).op(0);
      for (std::size_t j = 0; j < e.nops(); ++j) {
        long m = 0;
        if (j == i || used[j] || (m = powerOf(e.op(j), u)) == 0) continue;
        const Interval b = (*this)(u);
        const Interval sign = b.lo >= 0 ? Interval{1, 1} : b.hi <= 0 ? Interval{-1, -1} : Interval{-1, 1};
        r = mul(r, m == 1 ? sign : mul(sign, power(e.op(j), b, GiNaC::numeric(m - 1))));
        used[i] = used[j] = true;
        break;
      }
    }
    for (std::size_t i = 0; i < e.nops(); ++i) {
      if (!used[i]) r = mul(r, (*this)(e.op(i)));
    }
    return r;
  }

  static bool isInverseAbs(const GiNaC::ex& f) {
    return GiNaC::is_a<GiNaC::power>(f) && f.op(1).is_equal(-1) && GiNaC::is_a<GiNaC::function>(f.op(0)) &&
           functionOf(f.op(0)) == Function::Abs;
  }

  // m if f is u^m for a positive integer m, else 0.
  static long powerOf(const GiNaC::ex& f, const GiNaC::ex& u) {
    if (f.is_equal(u)) return 1;
    if (!GiNaC::is_a<GiNaC::power>(f) || !f.op(0).is_equal(u)) return 0;
    const auto& m = GiNaC::ex_to<GiNaC::numeric>(f.op(1));
    return m.is_pos_integer() ? m.to_long() : 0;
  }

  const Symbols& symbols_;
  const std::vector<Interval>& box_;
};

}  // namespace

Interval bound(const GiNaC::ex& e, const Symbols& symbols, const std::vector<Interval>& box) {
  if (box.size() != symbols.size()) throw std::invalid_argument("box has the wrong number of intervals");
  for (const Interval& x : box) {
    if (!(x.lo <= x.hi) || x.lo == kInf || x.hi == -kInf) {
      throw std::invalid_argument("box interval is not a closed interval of reals");
    }
  }
  return Bounder(symbols, box)(e);
}

}  // namespace obsctl::symbolic::detail
