#include "codegen/fixed_point_writer.hpp"

#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <vector>

#include "codegen/header_writer.hpp"
#include "spec/input_error.hpp"
#include "spec/noise_scenarios.hpp"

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
};

struct Term {
  double c;  // value multiplier
  Signal v;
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
  for (const Term& t : terms) {
    int k = 0;
    Sum::Piece piece;
    if (powerOfTwo(t.c, k)) {
      const int shift = k + frac - t.v.frac;
      piece.value = shifted(t.v.code, shift);
      piece.negative = t.c < 0;
      s.bound += std::fabs(t.c) * t.v.bound + (shift < 0 ? ulp : 0.0);
    } else {
      const int scale = frac + kMulShift - t.v.frac;
      const long q = std::lround(std::ldexp(t.c, scale));
      if (std::labs(q) > kCoefficientMax) return std::nullopt;
      if (q == 0) continue;  // below this format's resolution
      const double aq = std::fabs(static_cast<double>(q));
      const bool narrow = t.v.narrow;
      // obsctl_fx_mac16 drops v's low 16 bits: below |c| units, |c| / 2 on average.
      s.bound += std::ldexp(aq, -scale) * t.v.bound + (narrow ? aq : kMulErrorUlp) * ulp;
      // The floors lose 0.498 |c| / 2^8 + 0.5 on average; a subtracted product gains it.
      s.bias += (q > 0 ? 1.0 : -1.0) * (narrow ? 0.5 * aq : 0.498 * aq / 256.0 + 0.5);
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

std::string sinPhase(const Signal& v, double frequency, bool cosine) {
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
  return "obsctl_fx_sin_inline(" + phase + ")";
}

// Terms of a plant expression over (v, u), each times scale.
std::vector<Term> expressionTerms(const Spec& spec, const symbolic::Expression& e, const std::string& what,
                                  const std::vector<Signal>& v, const std::vector<Signal>& u, double scale) {
  const auto terms = e.sineTerms();
  if (!terms) refuse(spec, what + " = '" + e.toString() + "' is not a sum of c*v, c*sin(a*v) and c*cos(a*v)");
  std::vector<Term> out;
  for (const symbolic::SineTerm& t : *terms) {
    const Signal& s = t.variable < v.size() ? v[t.variable] : u[t.variable - v.size()];
    if (t.kind == symbolic::SineTerm::Kind::Linear) {
      out.push_back({scale * t.coefficient, s});
    } else {
      Signal sine{sinPhase(s, t.frequency, t.kind == symbolic::SineTerm::Kind::Cos), 31, 1.0, false, {}, 0};
      // |sin(a v)| reaches sin(|a| peak) when v reaches its peak (below a quarter turn),
      // so that is the sine's peak for the narrow test; a cosine's peak is 1.
      const double reach = std::min(std::fabs(t.frequency) * s.peak, M_PI / 2.0);
      sine.peak = t.kind == symbolic::SineTerm::Kind::Cos ? 1.0 : std::sin(reach);
      sine.narrow = narrowEnough(sine.frac, sine.peak);
      out.push_back({scale * t.coefficient, sine});
    }
  }
  return out;
}

std::vector<Signal> indexed(const std::string& name, const std::vector<int>& frac, const std::vector<double>& bound) {
  std::vector<Signal> s;
  for (std::size_t i = 0; i < frac.size(); ++i)
    s.push_back({name + "[" + std::to_string(i) + "]", frac[i], bound[i], true, name, static_cast<int>(i)});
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

// The row's increment rounded to the state's format stateFrac, as one C expression.
std::string increment(const Spec& spec, const std::vector<Group>& groups, int stateFrac, const std::string& state) {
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
  for (std::size_t k = 0, g = 0; g < groups.size(); ++g) {
    if (groups[g].terms.empty()) continue;
    const Placement& p = own[k++];
    const int down = p.frac - frac;
    // The floors of the products lose p.sum.bias units on average; the constant puts them
    // back, and rounds the shift to the common format to nearest.
    const long long constant = std::llround(p.sum.bias) + (down > 0 ? (1LL << (down - 1)) : 0);
    std::string group = "(" + p.sum.code(constant) + ")";
    if (groups[g].noisy) group = "obsctl_fx_noisy(" + group + ", fnoise)";
    code += (code.empty() ? "" : " + ") + (down > 0 ? "obsctl_fx_shr(" + group + ", " + std::to_string(down) + ")" : group);
  }
  const int guard = frac - stateFrac;
  if (code.empty()) return "0";
  return "obsctl_fx_shr(" + code + " + " + std::to_string(guard > 0 ? (1LL << (guard - 1)) : 0) + "L, " + std::to_string(guard) + ")";
}

}  // namespace

FixedPointStep fixedPointStep(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const Eigen::VectorXd& peaks) {
  const int n = spec.n(), m = spec.m(), p = spec.p();
  if (spec.firmware.integrator != "euler") refuse(spec, "only the Euler integrator has a fixed-point step");
  const double dt = 1.0 / spec.firmware.rateHz;
  double amax = 0.0;
  const std::vector<NoiseScenario> scenarios = noiseScenarios(spec);
  for (const NoiseScenario& s : scenarios) amax = std::max(amax, s.amplitude);
  if (amax >= 0.5) refuse(spec, "a noise amplitude of 0.5 or more does not fit the Q16 noise factor");

  // States: from the reference's peaks with headroom, saturating.
  std::vector<int> xFrac(static_cast<std::size_t>(n));
  std::vector<double> xBound(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double peak = std::max(peaks(i), std::ldexp(1.0, -20)) * kFixedHeadroom;
    xFrac[static_cast<std::size_t>(i)] = std::min(kFixedMaxFrac, 31 - static_cast<int>(std::ceil(std::log2(peak))));
    xBound[static_cast<std::size_t>(i)] = limit(xFrac[static_cast<std::size_t>(i)]);
  }
  std::vector<Signal> xhat = indexed("xhat", xFrac, xBound), x = indexed("x", xFrac, xBound);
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
  for (int j = 0; j < m; ++j) {
    std::vector<Term> t;
    for (int c = 0; c < n; ++c)
      if (keptInHotPath(K, j, c)) t.push_back({-K(j, c), xhat[static_cast<std::size_t>(c)]});
    const auto placed = place(t, 1.0);
    if (!placed) refuse(spec, "u" + std::to_string(j + 1) + " has no int32 format");
    uFrac.push_back(placed->frac);
    uBound.push_back(placed->sum.bound);
    uCode.push_back(placed->sum.code());
  }
  std::vector<Signal> u = indexed("u", uFrac, uBound);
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
  for (int j = 0; j < p; ++j) {
    const std::string what = "plant.g[" + std::to_string(j + 1) + "]";
    const symbolic::Expression& g = spec.g[static_cast<std::size_t>(j)];
    const auto placed = place(expressionTerms(spec, g, what, x, u, 1.0), 2.0 + amax);
    if (!placed) refuse(spec, "y" + std::to_string(j + 1) + " has no int32 format");
    yFrac.push_back(placed->frac);
    eBound.push_back((2.0 + amax) * placed->sum.bound);
    gCode.push_back(placed->sum.code());
    gHatCode.push_back(emit(expressionTerms(spec, g, what, xhat, u, 1.0), placed->frac)->code());
  }
  // e_j's format is y_j's, sized by proven bounds: narrow by the reference's peak of e_j,
  // as u.
  std::vector<Signal> e;
  for (int j = 0; j < p; ++j) {
    Signal ej{"e[" + std::to_string(j) + "]", yFrac[static_cast<std::size_t>(j)], eBound[static_cast<std::size_t>(j)], false, {}, 0};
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
  // The plant integrates its own model ([plant.true]), the observer the design's.
  const Spec truth = plantModel(spec);
  for (int i = 0; i < n; ++i) {
    const int sf = xFrac[static_cast<std::size_t>(i)];
    std::vector<Term> model, modelHat, innovation;
    for (int c = 0; c < n; ++c) {
      if (truth.A(i, c) != 0.0) model.push_back({dt * truth.A(i, c), x[static_cast<std::size_t>(c)]});
      if (spec.A(i, c) != 0.0) modelHat.push_back({dt * spec.A(i, c), xhat[static_cast<std::size_t>(c)]});
    }
    for (int c = 0; c < m; ++c) {
      if (spec.B(i, c) == 0.0) continue;
      model.push_back({dt * spec.B(i, c), u[static_cast<std::size_t>(c)]});
      modelHat.push_back({dt * spec.B(i, c), u[static_cast<std::size_t>(c)]});
    }
    for (int c = 0; c < p; ++c)
      if (keptInHotPath(L, i, c)) innovation.push_back({dt * L(i, c), e[static_cast<std::size_t>(c)]});
    const std::string what = "plant.f[" + std::to_string(i + 1) + "]";
    const std::vector<Term> fx = expressionTerms(spec, truth.f[static_cast<std::size_t>(i)], what, x, u, dt);
    const std::vector<Term> fxh = expressionTerms(spec, spec.f[static_cast<std::size_t>(i)], what, xhat, u, dt);
    modelHat.insert(modelHat.end(), fxh.begin(), fxh.end());

    // The plant's f part is scaled by 1 + a s when the scenario puts noise on f.
    const auto plantRow = increment(spec, {{model, 1.0, false}, {fx, 1.0 + amax, true}}, sf, "x" + std::to_string(i + 1));
    plant << "  out[" << i << "] = obsctl_fx_add_sat(x[" << i << "], " << plantRow << ");\n";
    const auto observerRow = increment(spec, {{modelHat, 1.0, false}, {innovation, 1.0, false}}, sf, "xhat" + std::to_string(i + 1));
    observer << "  out[" << i << "] = obsctl_fx_add_sat(xhat[" << i << "], " << observerRow << ");\n";
  }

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

std::string fixedPointSection(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const Eigen::VectorXd& peaks) {
  return fixedPointStep(spec, K, L, peaks).section;
}

}  // namespace obsctl::codegen
