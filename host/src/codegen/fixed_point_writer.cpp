#include "codegen/fixed_point_writer.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <vector>

#include "codegen/header_writer.hpp"
#include "spec/input_error.hpp"
#include "spec/noise_scenarios.hpp"

extern "C" {
#include "loop/obsctl_fixed.h"  // OBSCTL_FX_SIN_ERR, the table sine's bound
}

namespace obsctl::codegen {
namespace {

// obsctl_fx_mul(v, c) = floor(floor(v / 2^8) c / 2^8): c carries kMulShift fractional
// bits more than the result keeps.
constexpr int kMulShift = 16;
// Generated products are obsctl_fx_mulu(v, |c|), added or subtracted.
constexpr long kCoefficientMax = 65535;
// |obsctl_fx_mulu(v, c) - v c / 2^16| < c 255 / 2^16 + 1 <= 256 units of the last place.
constexpr double kMulErrorUlp = 256.0;
// A product reads only the top 16 bits of a state (obsctl_fx_mac16) when half their
// resolution is at most this fraction of the state's peak (FIXED_POINT.md, "Narrow
// products"): 2^-13, an eighth of the 1e-3 accuracy asked of every signal.
constexpr double kNarrowResolution = 1.0 / 8192.0;
// obsctl_fx_mul (signed c, the sine argument and the noise) takes 15 bits.
constexpr long kSignedCoefficientMax = 32767;

// The rounding analysis (FIXED_POINT.md, "Rounding bound"): every signal of the step
// carries, beside its C code, a bound on its true value and on its error against the
// exact step, both in exact rationals over the state s = (x_1..x_n, xhat_1..xhat_n).
using Rational = mpq_class;

Rational pow2(int k) {
  Rational r(1);
  if (k >= 0)
    mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(k));
  else
    mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-k));
  return r;
}

// The bounds need only hold, not be tight to the last bit: a rational past kExactBits (its
// numerator's and denominator's bits together) is rounded outward to kKeptBits significant
// bits, so that long chains of products (pi's bounds in every sine, coefficients near 2^32)
// cannot grow the denominators without limit. The robot's bounds stay far below it.
constexpr std::size_t kExactBits = 512;
constexpr long kKeptBits = 128;

void roundOutward(Rational& q, bool up) {
  if (sgn(q) == 0) return;
  const std::size_t numBits = mpz_sizeinbase(q.get_num_mpz_t(), 2), denBits = mpz_sizeinbase(q.get_den_mpz_t(), 2);
  if (numBits + denBits <= kExactBits) return;
  const long shift = kKeptBits - (static_cast<long>(numBits) - static_cast<long>(denBits));  // q 2^shift ~ 2^kKeptBits
  mpz_class num = q.get_num(), den = q.get_den(), kept;
  if (shift >= 0)
    num <<= static_cast<mp_bitcnt_t>(shift);
  else
    den <<= static_cast<mp_bitcnt_t>(-shift);
  if (up)
    mpz_cdiv_q(kept.get_mpz_t(), num.get_mpz_t(), den.get_mpz_t());
  else
    mpz_fdiv_q(kept.get_mpz_t(), num.get_mpz_t(), den.get_mpz_t());
  q = Rational(kept) * pow2(static_cast<int>(-shift));
}

void addRel(std::vector<Rational>& to, const std::vector<Rational>& from, const Rational& k) {
  if (to.size() < from.size()) to.resize(from.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    to[i] += k * from[i];
    roundOutward(to[i], true);
  }
}

// |value| <= abs + sum_k rel_k |s_k|.
struct Lin {
  Rational abs;
  std::vector<Rational> rel;
};

// error in [lo, hi] + [-r, r] with r = sum_k rel_k |s_k|.
struct Err {
  Rational lo, hi;
  std::vector<Rational> rel;
};

Lin magnitude(const Err& e) { return Lin{std::max(abs(e.lo), abs(e.hi)), e.rel}; }

void addMag(Lin& to, const Lin& m, const Rational& k) {
  to.abs += k * m.abs;
  roundOutward(to.abs, true);
  addRel(to.rel, m.rel, k);
}

// e += k o, k of either sign.
void addScaled(Err& e, const Err& o, const Rational& k) {
  if (k >= 0) {
    e.lo += k * o.lo;
    e.hi += k * o.hi;
  } else {
    e.lo += k * o.hi;
    e.hi += k * o.lo;
  }
  roundOutward(e.lo, false);
  roundOutward(e.hi, true);
  addRel(e.rel, o.rel, abs(k));
}

// e += [-k m, k m], k >= 0.
void addSym(Err& e, const Lin& m, const Rational& k) {
  e.lo -= k * m.abs;
  e.hi += k * m.abs;
  roundOutward(e.lo, false);
  roundOutward(e.hi, true);
  addRel(e.rel, m.rel, k);
}

// e times a factor anywhere in [1 - a, 1 + a], a >= 0.
Err byFactor(const Err& e, const Rational& a) {
  Err out;
  const Rational down = 1 - a, up = 1 + a;
  out.lo = std::min(e.lo * down, e.lo * up);
  out.hi = std::max(e.hi * down, e.hi * up);
  roundOutward(out.lo, false);
  roundOutward(out.hi, true);
  for (const Rational& r : e.rel) {
    out.rel.push_back(r * up);
    roundOutward(out.rel.back(), true);
  }
  return out;
}

// pi between these (the 15 digits of 3.14159265358979323...).
const Rational& piLo() {
  static const Rational v("314159265358979/100000000000000");
  return v;
}
const Rational& piHi() {
  static const Rational v("314159265358980/100000000000000");
  return v;
}

// What the rounding analysis needs of the scenario: the largest |a s| 2^16 of the noise
// factor of y (as), and of f (0 when the scenario leaves f alone).
struct NoiseBounds {
  Rational y, f;
};

// A signal of the step: C expression of its raw int32, its fractional bits, and a bound
// on |value| that holds for every raw value the step can produce.
struct Signal {
  std::string code;
  int frac = 0;
  double bound = 0.0;
  bool inMemory = false;  // code names element index of array: products read it through a pointer
  std::string array;
  int index = 0;
  // Products may read only its top 16 bits (obsctl_fx_mac16): its format's resolution at
  // 16 bits is fine enough against its peak (kNarrowResolution, FIXED_POINT.md).
  bool narrow = false;
  double peak = 0.0;  // the largest |value| the double reference reached, 0 where unknown
  Lin mag;  // |true value|
  Err err;  // computed minus true value
};

Signal makeSignal(std::string code, int frac, double bound, bool inMemory, std::string array, int index) {
  Signal s;
  s.code = std::move(code);
  s.frac = frac;
  s.bound = bound;
  s.inMemory = inMemory;
  s.array = std::move(array);
  s.index = index;
  return s;
}

struct Term {
  double c;  // value multiplier, as the generator quantises it
  Signal v;
  Rational exact;  // the multiplier of the exact step (spec, gains, dt = 1 / rate_hz)
};

// A sum of terms in one format: its C code, a bound on |value| (roundings included, the
// constant not), and the expected rounding loss in units of the last place (the floors of
// obsctl_fx_mul lose on average 0.498 c / 2^8 + 0.5), which the caller adds back.
struct Sum {
  struct Piece {
    bool negative = false;
    std::string value;  // "x, 1" (array, index) for a product read from memory, else an int32 expression
    long coefficient = 0;  // of obsctl_fx_mac / obsctl_fx_msc; 0: value is added as is
    bool narrow = false;   // obsctl_fx_mac16 / obsctl_fx_msc16
  };
  std::vector<Piece> pieces;
  double bound = 0.0;
  double bias = 0.0;
  Lin mag;  // of the exact sum
  Err err;  // of the sum without its constant

  // C for constant + the pieces: products from memory accumulate through obsctl_fx_mac
  // and obsctl_fx_msc (one multiply-add in the AVR's registers), the rest is added.
  std::string code(long long constant = 0) const {
    std::string acc = std::to_string(constant) + "L";
    for (const Piece& p : pieces)
      if (p.coefficient != 0)
        acc = std::string(p.negative ? "obsctl_fx_msc" : "obsctl_fx_mac") + (p.narrow ? "16_at(" : "_at(") + acc + ", " + p.value + ", " +
              std::to_string(p.coefficient) + "u)";
    for (const Piece& p : pieces)
      if (p.coefficient == 0) acc += (p.negative ? " - " : " + ") + p.value;
    return acc;
  }
};

double limit(int frac) { return std::ldexp(1.0, 31 - frac); }

// obsctl_fx_noisy's product reads g's top 16 bits: floor(g / 2^16) fnoise is below
// g fnoise / 2^16 by less than |fnoise| units of g's last place, and the Q16 noise factor
// of amplitude a is at most a 2^16 + 1 (its mean over a scenario is 0, so no constant
// puts it back).
double noiseProductErrorUlp(double amplitude) { return amplitude * 65536.0 + 1.0; }

// Whether products may read a signal's top 16 bits: half their resolution (the mean loss
// is added back) is at most kNarrowResolution of the signal's peak.
bool narrowEnough(int frac, double peak) { return std::ldexp(1.0, 15 - frac) <= kNarrowResolution * peak; }

bool powerOfTwo(double c, int& k) {
  int e = 0;
  const double m = std::frexp(std::fabs(c), &e);
  if (m != 0.5) return false;
  k = e - 1;
  return true;
}

std::string shifted(const std::string& code, int shift) {
  if (shift == 0) return code;
  if (shift > 0) return "(int32_t)((uint32_t)(" + code + ") << " + std::to_string(shift) + ")";
  return "obsctl_fx_shr(" + code + ", " + std::to_string(-shift) + ")";
}

// The terms in format frac, or nothing when a coefficient does not fit in 16 bits there.
std::optional<Sum> emit(const std::vector<Term>& terms, int frac) {
  Sum s;
  const double ulp = std::ldexp(1.0, -frac);
  const Rational ulpQ = pow2(-frac);
  for (const Term& t : terms) {
    int k = 0;
    Sum::Piece piece;
    addMag(s.mag, t.v.mag, abs(t.exact));
    if (powerOfTwo(t.c, k)) {
      const int shift = k + frac - t.v.frac;
      piece.value = shifted(t.v.code, shift);
      piece.negative = t.c < 0;
      s.bound += std::fabs(t.c) * t.v.bound + (shift < 0 ? ulp : 0.0);
      const Rational c(t.c);
      addScaled(s.err, t.v.err, c);
      addSym(s.err, t.v.mag, abs(c - t.exact));
      // A right shift floors: below by up to one unit, above when subtracted.
      if (shift < 0) {
        if (t.c < 0)
          s.err.hi += ulpQ;
        else
          s.err.lo -= ulpQ;
      }
    } else {
      const int scale = frac + kMulShift - t.v.frac;
      const long q = std::lround(std::ldexp(t.c, scale));
      if (std::labs(q) > kCoefficientMax) return std::nullopt;
      if (q == 0) {  // below this format's resolution: the exact term is all error
        addSym(s.err, t.v.mag, abs(t.exact));
        continue;
      }
      const double aq = std::fabs(static_cast<double>(q));
      const bool narrow = t.v.narrow;
      // obsctl_fx_mac16 drops v's low 16 bits: below |c| units, |c| / 2 on average.
      s.bound += std::ldexp(aq, -scale) * t.v.bound + (narrow ? aq : kMulErrorUlp) * ulp;
      // The floors lose 0.498 |c| / 2^8 + 0.5 on average; a subtracted product gains it.
      s.bias += (q > 0 ? 1.0 : -1.0) * (narrow ? 0.5 * aq : 0.498 * aq / 256.0 + 0.5);
      const Rational cq = Rational(q) * pow2(-scale);
      addScaled(s.err, t.v.err, cq);
      addSym(s.err, t.v.mag, abs(cq - t.exact));
      // The product's floors (obsctl_fixed.h): below v c / 2^16 by at most |c| units
      // (narrow: v's low 16 bits) or 255 |c| / 2^16 + 1 (v's low byte, then the result's).
      const Rational loss = (narrow ? Rational(std::labs(q)) : Rational(255 * std::labs(q), 65536) + 1) * ulpQ;
      if (q > 0)
        s.err.lo -= loss;
      else
        s.err.hi += loss;
      piece.negative = q < 0;
      piece.narrow = narrow;
      if (t.v.inMemory) {
        piece.value = t.v.array + ", " + std::to_string(t.v.index);
        piece.coefficient = std::labs(q);
      } else {
        piece.value = std::string(narrow ? "obsctl_fx_mulu16(" : "obsctl_fx_mulu(") + t.v.code + ", " + std::to_string(std::labs(q)) + "u)";
      }
    }
    s.pieces.push_back(piece);
  }
  return s;
}

// The finest format in which the terms, scaled by growth (noise or a difference that can
// multiply the sum), never leave the int32 range.
struct Placed {
  Sum sum;
  int frac = 0;
};

std::optional<Placed> place(const std::vector<Term>& terms, double growth) {
  for (int frac = 62; frac >= -30; --frac) {
    const std::optional<Sum> s = emit(terms, frac);
    if (!s) continue;
    if (growth * s->bound + (2 * s->bias + 1) * std::ldexp(1.0, -frac) < limit(frac)) return Placed{*s, frac};
  }
  return std::nullopt;
}

[[noreturn]] void refuse(const Spec& spec, const std::string& reason) {
  throw InputError(spec.path, "firmware.arithmetic", "fixed point: " + reason);
}

// sin(a v) (or cos) as the step computes it: the code, and its error and magnitude.
Signal sine(const Signal& v, double frequency, bool cosine) {
  const double turns = frequency / (2.0 * M_PI);
  int scale = static_cast<int>(std::floor(std::log2(static_cast<double>(kSignedCoefficientMax) / std::fabs(turns))));
  long q = std::lround(std::ldexp(turns, scale));
  while (std::labs(q) > kSignedCoefficientMax) q = std::lround(std::ldexp(turns, --scale));
  const int frac = v.frac + scale - kMulShift;  // of the product, in turns
  // A narrow argument reads v's top 16 bits; q / 2 puts back the mean of what they drop.
  const std::string product =
      v.narrow ? "(obsctl_fx_mul16(" + v.code + ", " + std::to_string(q) + ") + " + std::to_string(std::lround(static_cast<double>(q) / 2.0)) + "L)"
               : "obsctl_fx_mul(" + v.code + ", " + std::to_string(q) + ")";
  std::string phase = frac <= 32 ? "((uint32_t)" + product + " << " + std::to_string(32 - frac) + ")"
                                 : "(uint32_t)(" + product + " >> " + std::to_string(frac - 32) + ")";
  if (cosine) phase += " + 0x40000000UL";
  Signal out = makeSignal("obsctl_fx_sin_inline(" + phase + ")", 31, 1.0, false, {}, 0);

  // The phase, in turns, against (q 2^-scale) v: the product's floors (|q| / 2 + 1 units
  // with the mean put back, 255 |q| / 2^16 + 1 without), and one 2^-32 more when the
  // product is shifted right into the u32 phase.
  const Rational aq(std::labs(q));
  Rational turnError = v.narrow ? Rational(aq / 2 + 1) : Rational(Rational(255) * aq / 65536 + 1);
  turnError *= pow2(-frac);
  if (frac > 32) turnError += pow2(-32);
  // |2 pi phase - a v_true| <= 2 pi turnError + |2 pi c - a| |v| + |a| |v - v_true|, with
  // c = q 2^-scale the turns per unit the step uses and |v| <= |v_true| + |v - v_true|.
  const Rational a(frequency), c = Rational(q) * pow2(-scale);
  const Rational slope = std::max(abs(2 * piLo() * c - a), abs(2 * piHi() * c - a));
  const Lin vErr = magnitude(v.err);
  out.err.hi = Rational(OBSCTL_FX_SIN_ERR) + 2 * piHi() * turnError;
  out.err.lo = -out.err.hi;
  addSym(out.err, v.mag, slope);
  addSym(out.err, vErr, slope + abs(a));
  if (cosine)
    out.mag.abs = 1;
  else
    addMag(out.mag, v.mag, abs(a));  // |sin(a v)| <= |a| |v|
  return out;
}

// Terms of a plant expression over (v, u), each times scale (exactScale in the exact step).
std::vector<Term> expressionTerms(const Spec& spec, const symbolic::Expression& e, const std::string& what,
                                  const std::vector<Signal>& v, const std::vector<Signal>& u, double scale,
                                  const Rational& exactScale) {
  const auto terms = e.sineTerms();
  if (!terms) refuse(spec, what + " = '" + e.toString() + "' is not a sum of c*v, c*sin(a*v) and c*cos(a*v)");
  std::vector<Term> out;
  for (const symbolic::SineTerm& t : *terms) {
    const Signal& s = t.variable < v.size() ? v[t.variable] : u[t.variable - v.size()];
    const Rational exact = exactScale * Rational(t.coefficient);
    if (t.kind == symbolic::SineTerm::Kind::Linear) {
      out.push_back({scale * t.coefficient, s, exact});
    } else {
      Signal sn = sine(s, t.frequency, t.kind == symbolic::SineTerm::Kind::Cos);
      // |sin(a v)| reaches sin(|a| peak) when v reaches its peak (below a quarter turn),
      // so that is the sine's peak for the narrow test; a cosine's peak is 1.
      const double reach = std::min(std::fabs(t.frequency) * s.peak, M_PI / 2.0);
      sn.peak = t.kind == symbolic::SineTerm::Kind::Cos ? 1.0 : std::sin(reach);
      sn.narrow = narrowEnough(sn.frac, sn.peak);
      out.push_back({scale * t.coefficient, sn, exact});
    }
  }
  return out;
}

// State signals: held exactly (no error), |value| = |s_(first + i)|.
std::vector<Signal> indexed(const std::string& name, const std::vector<int>& frac, const std::vector<double>& bound,
                            std::size_t first) {
  std::vector<Signal> s;
  for (std::size_t i = 0; i < frac.size(); ++i) {
    s.push_back(makeSignal(name + "[" + std::to_string(i) + "]", frac[i], bound[i], true, name, static_cast<int>(i)));
    s.back().mag.rel.assign(first + i + 1, Rational(0));
    s.back().mag.rel[first + i] = 1;
  }
  return s;
}

std::string list(const std::vector<int>& v) {
  std::string s = "{";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "}";
}

std::string rawInit(const Eigen::VectorXd& v, const std::vector<int>& frac) {
  std::string s = "{";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + std::to_string(std::llround(std::ldexp(v(i), frac[static_cast<std::size_t>(i)]))) + "L";
  return s + "}";
}

// A group of increment terms; growth is what noise can multiply it by, and noisy ones
// get "+ obsctl_fx_mul(g, fnoise)" (the scenario's noise on f).
struct Group {
  std::vector<Term> terms;
  double growth;
  bool noisy;
};

struct Increment {
  std::string code;
  Err err;  // of the increment against the exact one (the groups' exact terms, noise included)
};

// The row's increment rounded to the state's format stateFrac, as one C expression.
// fnoise: the largest |fnoise| of the scenario the error is for (0: f is not noisy).
Increment increment(const Spec& spec, const std::vector<Group>& groups, int stateFrac, const std::string& state,
                    const Rational& fnoise) {
  struct Placement {
    Sum sum;
    int frac;
  };
  // Each group alone, in its finest format (constant and noise product included).
  std::vector<Placement> own;
  for (const Group& g : groups) {
    if (g.terms.empty()) continue;
    std::optional<Placement> best;
    for (int frac = 62; frac >= stateFrac && !best; --frac) {
      const auto sum = emit(g.terms, frac);
      if (!sum) continue;
      const double ulp = std::ldexp(1.0, -frac);
      const double noiseUlp = g.noisy ? noiseProductErrorUlp(g.growth - 1.0) : 0.0;
      if (g.growth * (sum->bound + noiseUlp * ulp) + (2 * sum->bias + 2) * ulp < limit(frac)) best = Placement{*sum, frac};
    }
    if (!best) refuse(spec, "a term of the increment of " + state + " can exceed the state's format (step too large)");
    own.push_back(*best);
  }
  // The finest common format that holds the sum of the groups and the rounding constant.
  int frac = own.empty() ? stateFrac : own.front().frac;
  for (const Placement& p : own) frac = std::min(frac, p.frac);
  for (;; --frac) {
    if (frac < stateFrac) refuse(spec, "the increment of " + state + " can exceed the state's format (step too large)");
    double bound = std::ldexp(1.0, frac - stateFrac) / 2.0 * std::ldexp(1.0, -frac);
    for (std::size_t k = 0, g = 0; g < groups.size(); ++g) {
      if (groups[g].terms.empty()) continue;
      const double ulp = std::ldexp(1.0, -own[k].frac);
      bound += groups[g].growth * (own[k].sum.bound + (groups[g].noisy ? noiseProductErrorUlp(groups[g].growth - 1.0) : 0.0) * ulp) +
               (2 * own[k].sum.bias + 2) * ulp + std::ldexp(1.0, -frac);
      ++k;
    }
    if (bound < limit(frac)) break;
  }
  std::string code;
  Err err;
  const Rational commonUlp = pow2(-frac);
  for (std::size_t k = 0, g = 0; g < groups.size(); ++g) {
    if (groups[g].terms.empty()) continue;
    const Placement& p = own[k++];
    const int down = p.frac - frac;
    // The floors of the products lose p.sum.bias units on average; the constant puts them
    // back, and rounds the shift to the common format to nearest.
    const long long constant = std::llround(p.sum.bias) + (down > 0 ? (1LL << (down - 1)) : 0);
    std::string group = "(" + p.sum.code(constant) + ")";
    Err e = p.sum.err;
    e.lo += Rational(static_cast<long>(constant)) * pow2(-p.frac);
    e.hi += Rational(static_cast<long>(constant)) * pow2(-p.frac);
    if (groups[g].noisy) {
      group = "obsctl_fx_noisy(" + group + ", fnoise)";
      // g (1 + fnoise / 2^16) against the exact (1 + fnoise / 2^16) g_true, and the
      // product from g's top 16 bits: off by less than |fnoise| units.
      e = byFactor(e, fnoise / 65536);
      e.lo -= fnoise * pow2(-p.frac);
      e.hi += fnoise * pow2(-p.frac);
    }
    if (down > 0) e.lo -= commonUlp;  // the shift floors
    addScaled(err, e, Rational(1));
    code += (code.empty() ? "" : " + ") + (down > 0 ? "obsctl_fx_shr(" + group + ", " + std::to_string(down) + ")" : group);
  }
  const int guard = frac - stateFrac;
  if (code.empty()) return {"0", err};
  const long long half = guard > 0 ? (1LL << (guard - 1)) : 0;
  err.lo += Rational(static_cast<long>(half)) * commonUlp;
  err.hi += Rational(static_cast<long>(half)) * commonUlp;
  if (guard > 0) err.lo -= pow2(-stateFrac);
  return {"obsctl_fx_shr(" + code + " + " + std::to_string(half) + "L, " + std::to_string(guard) + ")", err};
}

}  // namespace

namespace {

// The rows' errors over s = (x, xhat) as the error w of z = (x, e), e = x - xhat:
// w_x = the plant row's, w_e = the plant row's minus the observer row's, and
// |xhat_j| <= |x_j| + |e_j| turns a bound in |xhat| into one in |x| and |e|.
FixedPointRounding toStateError(const std::vector<Err>& plant, const std::vector<Err>& observer,
                                const std::vector<int>& xFrac, const NoiseBounds& noise) {
  const std::size_t n = plant.size();
  FixedPointRounding r;
  r.lo.resize(2 * n);
  r.hi.resize(2 * n);
  r.rel.assign(2 * n, std::vector<mpq_class>(2 * n, mpq_class(0)));
  auto addInZ = [&](std::vector<mpq_class>& row, const std::vector<Rational>& rel) {
    for (std::size_t k = 0; k < rel.size(); ++k) {
      if (k < n) {
        row[k] += rel[k];
      } else {
        row[k - n] += rel[k];
        row[k] += rel[k];
      }
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    r.lo[i] = plant[i].lo;
    r.hi[i] = plant[i].hi;
    addInZ(r.rel[i], plant[i].rel);
    r.lo[n + i] = plant[i].lo - observer[i].hi;
    r.hi[n + i] = plant[i].hi - observer[i].lo;
    addInZ(r.rel[n + i], plant[i].rel);
    addInZ(r.rel[n + i], observer[i].rel);
  }
  r.stateFrac = xFrac;
  r.amplitudeY = noise.y / 65536;
  r.amplitudeF = noise.f / 65536;
  return r;
}

// The generator: the C of the step, and (when rounding is given) the bound on its error
// against the exact step for the scenario whose noise bounds are noise.
FixedPointStep generate(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, const Eigen::VectorXd& peaks,
                     const NoiseBounds& noise, FixedPointRounding* rounding) {
  const int n = spec.n(), m = spec.m(), p = spec.p();
  const Rational dtExact = 1 / Rational(spec.firmware.rateHz);
  if (spec.firmware.integrator != "euler") refuse(spec, "only the Euler integrator has a fixed-point step");
  const double dt = 1.0 / spec.firmware.rateHz;
  double amax = 0.0;
  const std::vector<NoiseScenario> scenarios = noiseScenarios(spec);
  for (const NoiseScenario& s : scenarios) amax = std::max(amax, s.amplitude);
  if (amax >= 0.5) refuse(spec, "a noise amplitude of 0.5 or more does not fit the Q16 noise factor");

  // States: from the reference's peaks with headroom, saturating.
  std::vector<int> xFrac(static_cast<std::size_t>(n));
  std::vector<double> xBound(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < peaks.size(); ++k)
    if (!fixedPointPeakFits(peaks(k)))
      refuse(spec, "a peak of the double reference is " + std::to_string(peaks(k)) + ": no 32-bit format holds it");
  for (int i = 0; i < n; ++i) {
    const double peak = std::max(peaks(i), std::ldexp(1.0, -20)) * kFixedHeadroom;
    xFrac[static_cast<std::size_t>(i)] = std::min(kFixedMaxFrac, 31 - static_cast<int>(std::ceil(std::log2(peak))));
    xBound[static_cast<std::size_t>(i)] = limit(xFrac[static_cast<std::size_t>(i)]);
  }
  std::vector<Signal> xhat = indexed("xhat", xFrac, xBound, static_cast<std::size_t>(n)), x = indexed("x", xFrac, xBound, 0);
  for (int i = 0; i < n; ++i) {
    // Half the resolution of the state's top 16 bits (the mean loss is added back), against
    // its peak: the model terms then see the state within that fraction of its peak.
    const bool narrow = narrowEnough(xFrac[static_cast<std::size_t>(i)], peaks(i));
    x[static_cast<std::size_t>(i)].narrow = xhat[static_cast<std::size_t>(i)].narrow = narrow;
    x[static_cast<std::size_t>(i)].peak = xhat[static_cast<std::size_t>(i)].peak = peaks(i);
  }

  // u = -K xhat.
  std::vector<int> uFrac;
  std::vector<double> uBound;
  std::vector<std::string> uCode;
  std::vector<Err> uErr;
  std::vector<Lin> uMag;
  for (int j = 0; j < m; ++j) {
    std::vector<Term> t;
    Err dropped;  // the entries the hot path leaves out are all error
    Lin droppedMag;
    for (int c = 0; c < n; ++c) {
      const Rational exact = -Rational(K(j, c));
      if (keptInHotPath(K, j, c)) {
        t.push_back({-K(j, c), xhat[static_cast<std::size_t>(c)], exact});
      } else {
        addSym(dropped, xhat[static_cast<std::size_t>(c)].mag, abs(exact));
        addMag(droppedMag, xhat[static_cast<std::size_t>(c)].mag, abs(exact));
      }
    }
    const auto placed = place(t, 1.0);
    if (!placed) refuse(spec, "u" + std::to_string(j + 1) + " has no int32 format");
    uFrac.push_back(placed->frac);
    uBound.push_back(placed->sum.bound);
    uCode.push_back(placed->sum.code());
    uErr.push_back(placed->sum.err);
    addScaled(uErr.back(), dropped, Rational(1));
    uMag.push_back(placed->sum.mag);
    addMag(uMag.back(), droppedMag, Rational(1));
  }
  std::vector<Signal> u = indexed("u", uFrac, uBound, 0);
  for (int j = 0; j < m; ++j) {
    u[static_cast<std::size_t>(j)].mag = uMag[static_cast<std::size_t>(j)];
    u[static_cast<std::size_t>(j)].err = uErr[static_cast<std::size_t>(j)];
  }
  // u's format comes from its proven bound, not its peak, so its top 16 bits may be
  // coarse against what it reaches: narrow only when the reference's peak of u_j is
  // known and the same test as a state's holds.
  const bool peaksOfUAndE = peaks.size() >= n + m + p;
  if (peaksOfUAndE)
    for (int j = 0; j < m; ++j) {
      Signal& s = u[static_cast<std::size_t>(j)];
      s.peak = peaks(n + j);
      s.narrow = narrowEnough(s.frac, s.peak);
    }

  // y = g(x, u), with room for the noise and for e = y - g(xhat, u) in the same format.
  std::vector<int> yFrac;
  std::vector<double> eBound;
  std::vector<std::string> gCode, gHatCode;
  std::vector<Err> eErr;
  std::vector<Lin> eMag;
  const Rational asMax = noise.y / 65536;  // |a s| of the noise factor of y
  for (int j = 0; j < p; ++j) {
    const std::string what = "plant.g[" + std::to_string(j + 1) + "]";
    const symbolic::Expression& g = spec.g[static_cast<std::size_t>(j)];
    const auto placed = place(expressionTerms(spec, g, what, x, u, 1.0, Rational(1)), 2.0 + amax);
    if (!placed) refuse(spec, "y" + std::to_string(j + 1) + " has no int32 format");
    yFrac.push_back(placed->frac);
    eBound.push_back((2.0 + amax) * placed->sum.bound);
    gCode.push_back(placed->sum.code());
    const Sum ghat = *emit(expressionTerms(spec, g, what, xhat, u, 1.0, Rational(1)), placed->frac);
    gHatCode.push_back(ghat.code());
    // y = g (1 + as / 2^16) + obsctl_fx_mul's floors (|as| 255 / 2^16 + 1 units at most)
    // against the exact g_true (1 + as / 2^16); e = y - ghat, exact in the integers.
    Err y = byFactor(placed->sum.err, asMax);
    if (noise.y > 0) {
      const Rational ulpY = pow2(-placed->frac);
      y.lo -= (Rational(255) * noise.y / 65536 + 1) * ulpY;
      y.hi += Rational(255) * noise.y / 65536 * ulpY;
    }
    Err ej = y;
    addScaled(ej, ghat.err, Rational(-1));
    eErr.push_back(ej);
    Lin mag;
    addMag(mag, placed->sum.mag, 1 + asMax);
    addMag(mag, ghat.mag, Rational(1));
    eMag.push_back(mag);
  }
  // e_j's format is y_j's, sized by proven bounds: narrow by the reference's peak of e_j,
  // as u.
  std::vector<Signal> e;
  for (int j = 0; j < p; ++j) {
    Signal ej = makeSignal("e[" + std::to_string(j) + "]", yFrac[static_cast<std::size_t>(j)], eBound[static_cast<std::size_t>(j)], false, {}, 0);
    ej.mag = eMag[static_cast<std::size_t>(j)];
    ej.err = eErr[static_cast<std::size_t>(j)];
    if (peaksOfUAndE) {
      ej.peak = peaks(n + m + j);
      ej.narrow = narrowEnough(ej.frac, ej.peak);
    }
    e.push_back(ej);
  }

  // Increments: dt (A v + B u + f(v)) (+ dt L e). Each group of terms is summed in the
  // finest format that holds it alone, so a coefficient keeps its precision when another
  // group (L e, with its loose proven bound) dominates the row; the groups then meet in
  // the finest format that holds their sum, and that rounds to the state's format.
  std::ostringstream plant, observer;
  std::vector<Err> plantErr, observerErr;
  // The plant integrates its own model ([plant.true]), the observer the design's.
  const Spec truth = plantModel(spec);
  for (int i = 0; i < n; ++i) {
    const int sf = xFrac[static_cast<std::size_t>(i)];
    std::vector<Term> model, modelHat, innovation;
    for (int c = 0; c < n; ++c) {
      if (truth.A(i, c) != 0.0)
        model.push_back({dt * truth.A(i, c), x[static_cast<std::size_t>(c)], dtExact * Rational(truth.A(i, c))});
      if (spec.A(i, c) != 0.0)
        modelHat.push_back({dt * spec.A(i, c), xhat[static_cast<std::size_t>(c)], dtExact * Rational(spec.A(i, c))});
    }
    for (int c = 0; c < m; ++c) {
      if (spec.B(i, c) == 0.0) continue;
      const Rational exact = dtExact * Rational(spec.B(i, c));
      model.push_back({dt * spec.B(i, c), u[static_cast<std::size_t>(c)], exact});
      modelHat.push_back({dt * spec.B(i, c), u[static_cast<std::size_t>(c)], exact});
    }
    Err droppedL;  // the entries of L the hot path leaves out are all error
    for (int c = 0; c < p; ++c) {
      const Rational exact = dtExact * Rational(L(i, c));
      if (keptInHotPath(L, i, c))
        innovation.push_back({dt * L(i, c), e[static_cast<std::size_t>(c)], exact});
      else
        addSym(droppedL, e[static_cast<std::size_t>(c)].mag, abs(exact));
    }
    const std::string what = "plant.f[" + std::to_string(i + 1) + "]";
    const std::vector<Term> fx = expressionTerms(spec, truth.f[static_cast<std::size_t>(i)], what, x, u, dt, dtExact);
    const std::vector<Term> fxh = expressionTerms(spec, spec.f[static_cast<std::size_t>(i)], what, xhat, u, dt, dtExact);
    modelHat.insert(modelHat.end(), fxh.begin(), fxh.end());

    // The plant's f part is scaled by 1 + a s when the scenario puts noise on f.
    const Increment plantRow =
        increment(spec, {{model, 1.0, false}, {fx, 1.0 + amax, true}}, sf, "x" + std::to_string(i + 1), noise.f);
    plant << "  out[" << i << "] = obsctl_fx_add_sat(x[" << i << "], " << plantRow.code << ");\n";
    Increment observerRow =
        increment(spec, {{modelHat, 1.0, false}, {innovation, 1.0, false}}, sf, "xhat" + std::to_string(i + 1), Rational(0));
    addScaled(observerRow.err, droppedL, Rational(1));
    observer << "  out[" << i << "] = obsctl_fx_add_sat(xhat[" << i << "], " << observerRow.code << ");\n";
    plantErr.push_back(plantRow.err);
    observerErr.push_back(observerRow.err);
  }
  if (rounding != nullptr) *rounding = toStateError(plantErr, observerErr, xFrac, noise);

  std::ostringstream h;
  h << "/* The fixed-point step (common/loop/FIXED_POINT.md). Raw int32 values, value = raw 2^-frac.\n"
       " * States: formats from the largest |x_i|, |xhat_i| of the double reference over every\n"
       " * scenario times " << kFixedHeadroom << " (empirical, so the state updates saturate); every other\n"
       " * signal's format from a bound over the state formats' whole int32 range (proven: no\n"
       " * overflow, no saturation needed). obsctl_fx_mul(v, c) = v c / 2^16 rounded down. */\n";
  h << "#include \"loop/obsctl_fixed.h\"\n";
  h << "#define OBSCTL_FX_X_FRAC " << list(xFrac) << "\n";
  h << "#define OBSCTL_FX_U_FRAC " << list(uFrac) << "\n";
  h << "#define OBSCTL_FX_Y_FRAC " << list(yFrac) << "\n";
  h << "#define OBSCTL_FX_X0_INIT " << rawInit(spec.design.x0, xFrac) << "\n";
  h << "#define OBSCTL_FX_XHAT0_INIT " << rawInit(spec.design.xhat0, xFrac) << "\n";
  h << "/* Noise amplitude per scenario in Q15. */\n#define OBSCTL_FX_NOISE_A_Q15 {";
  for (std::size_t s = 0; s < scenarios.size(); ++s)
    h << (s ? ", " : "") << std::lround(std::ldexp(scenarios[s].amplitude, 15));
  h << "}\n\n";

  h << "static inline void obsctl_fx_hot_control(const obsctl_fx_t xhat[OBSCTL_N], obsctl_fx_t u[OBSCTL_M]) {\n  (void)xhat;\n";
  for (int j = 0; j < m; ++j) h << "  u[" << j << "] = " << uCode[static_cast<std::size_t>(j)] << ";\n";
  h << "}\n\n";
  // An output no observer row reads (its column of L is below the hot path's threshold)
  // is telemetry only: the step leaves it out, and it is computed from the record when
  // read (obsctl_loop_field), which happens only for the samples sent.
  std::vector<bool> inLoop(static_cast<std::size_t>(p), false);
  for (int j = 0; j < p; ++j)
    for (int i = 0; i < n; ++i)
      if (keptInHotPath(L, i, j)) inLoop[static_cast<std::size_t>(j)] = true;
  h << "/* 1 where the observer reads output j (the step computes it), 0 where it is computed\n"
       "   when read (obsctl_fx_telemetry_y, from the record). */\n";
  h << "#define OBSCTL_FX_Y_IN_LOOP {";
  for (int j = 0; j < p; ++j) h << (j ? ", " : "") << (inLoop[static_cast<std::size_t>(j)] ? 1 : 0);
  h << "}\n\n";
  h << "/* y = g(x, u) in the OBSCTL_FX_Y_FRAC formats, the outputs the observer reads. */\n";
  h << "static inline void obsctl_fx_hot_g(const obsctl_fx_t x[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], obsctl_fx_t out[OBSCTL_P]) {\n  (void)x;\n  (void)u;\n  (void)out;\n";
  for (int j = 0; j < p; ++j)
    if (inLoop[static_cast<std::size_t>(j)]) h << "  out[" << j << "] = " << gCode[static_cast<std::size_t>(j)] << ";\n";
  h << "}\n\n";
  h << "/* Their noise, y (1 + as / 2^16) (the y formats leave room for it). */\n";
  h << "static inline void obsctl_fx_hot_noise_y(obsctl_fx_t y[OBSCTL_P], int16_t as) {\n  (void)y;\n  (void)as;\n";
  for (int j = 0; j < p; ++j)
    if (inLoop[static_cast<std::size_t>(j)]) h << "  y[" << j << "] += obsctl_fx_mul(y[" << j << "], as);\n";
  h << "}\n\n";
  h << "/* Output j, noise included, of a step that started at x and used u and noise factor as:\n"
       "   the same arithmetic as the step's for an output it computes. */\n";
  h << "static inline obsctl_fx_t obsctl_fx_telemetry_y(const obsctl_fx_t x[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], int16_t as, uint8_t j) {\n"
       "  obsctl_fx_t y;\n  (void)x;\n  (void)u;\n  switch (j) {\n";
  for (int j = 0; j < p; ++j)
    h << "    case " << j << ": y = " << gCode[static_cast<std::size_t>(j)] << "; break;\n";
  h << "    default: return 0;\n  }\n  return as != 0 ? y + obsctl_fx_mul(y, as) : y;\n}\n\n";
  h << "static inline void obsctl_fx_hot_ghat(const obsctl_fx_t xhat[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], obsctl_fx_t out[OBSCTL_P]) {\n  (void)xhat;\n  (void)u;\n";
  for (int j = 0; j < p; ++j) h << "  out[" << j << "] = " << gHatCode[static_cast<std::size_t>(j)] << ";\n";
  h << "}\n\n";
  h << "/* Plant: out = x + dt (A x + B u + (1 + fnoise / 2^16) f(x)). */\n";
  h << "static inline void obsctl_fx_hot_euler_plant(const obsctl_fx_t x[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], int16_t fnoise, obsctl_fx_t out[OBSCTL_N]) {\n  (void)u;\n  (void)fnoise;\n";
  h << plant.str() << "}\n\n";
  h << "/* Observer: out = xhat + dt (A xhat + B u + f(xhat) + L e). */\n";
  h << "static inline void obsctl_fx_hot_euler_observer(const obsctl_fx_t xhat[OBSCTL_N], const obsctl_fx_t u[OBSCTL_M], const obsctl_fx_t e[OBSCTL_P], obsctl_fx_t out[OBSCTL_N]) {\n  (void)u;\n  (void)e;\n";
  h << observer.str() << "}\n\n";
  return {xFrac, uFrac, yFrac, h.str()};
}

}  // namespace

bool fixedPointPeakFits(double peak) { return std::isfinite(peak) && peak >= 0.0 && peak <= std::ldexp(1.0, 60); }

std::string fixedPointSection(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const Eigen::VectorXd& peaks) {
  return generate(spec, K, L, peaks, NoiseBounds{}, nullptr).section;
}

FixedPointStep fixedPointStep(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const Eigen::VectorXd& peaks) {
  return generate(spec, K, L, peaks, NoiseBounds{}, nullptr);
}

FixedPointRounding fixedPointRounding(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                      const Eigen::VectorXd& peaks, int scenario) {
  const NoiseScenario sc = noiseScenarios(spec).at(static_cast<std::size_t>(scenario));
  // The step's as = (sine's top 16 bits, Q15) times (a in Q15), shifted to Q16: at most
  // twice the Q15 amplitude (obsctl_loop_fixed.c); fnoise is as when f is noisy.
  const Rational aq15(std::lround(std::ldexp(sc.amplitude, 15)));
  NoiseBounds noise{2 * aq15, sc.onF ? Rational(2 * aq15) : Rational(0)};
  FixedPointRounding r;
  generate(spec, K, L, peaks, noise, &r);
  return r;
}

}  // namespace obsctl::codegen
