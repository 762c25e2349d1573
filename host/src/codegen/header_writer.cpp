#include "codegen/header_writer.hpp"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "codegen/fixed_point_writer.hpp"
#include "codegen/hot_path.hpp"
#include "obsctl_vocabulary.h"
#include "spec/noise_scenarios.hpp"
#include "util/sha256.hpp"

#ifndef OBSCTL_VERSION
#define OBSCTL_VERSION "unknown"
#endif

namespace obsctl::codegen {

// An entry below the float resolution of its matrix (2^-24 of the largest magnitude) is
// left out of the hot path: rounding the matrix to float already moves every entry by up
// to that much, so such an entry (an SDP solver's 1e-13 in place of a structural zero,
// say) is noise the float loop cannot represent, yet it costs the AVR a multiply-add and
// can keep a whole nonlinear output term alive. The *_INIT macros keep it.
bool keptInHotPath(const Eigen::MatrixXd& M, Eigen::Index r, Eigen::Index c) {
  const double resolution = M.size() ? std::ldexp(M.cwiseAbs().maxCoeff(), -24) : 0.0;
  return M(r, c) != 0.0 && std::fabs(M(r, c)) > resolution;
}

namespace {

// The contents of a C string literal holding text: quote, backslash and '?' (a trigraph
// such as ??/ would be a backslash in ISO C modes) escaped, anything not printable ASCII
// as a three-digit octal escape (a hex escape would swallow the digits after it).
std::string cStringContent(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\' || c == '?') {
      out += '\\';
      out += ch;
    } else if (c < 0x20 || c >= 0x7f) {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\%03o", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

// Text inside a /* */ comment: no "*/" to end it early, no "/*" to nest one, no line break
// or other control character to start a line of code, no "??/" to splice a line.
std::string commentText(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c == 0x7f) {
      out += ' ';
    } else if ((ch == '/' && !out.empty() && out.back() == '*') || (ch == '*' && !out.empty() && out.back() == '/')) {
      out += ' ';
      out += ch;
    } else if (ch == '?' && !out.empty() && out.back() == '?') {
      out += " ?";
    } else {
      out += ch;
    }
  }
  return out;
}

std::string matrixInit(const Eigen::MatrixXd& m) {
  std::string s = "{";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s += r ? ", {" : "{";
    for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + floatLiteral(m(r, c));
    s += "}";
  }
  return s + "}";
}

std::string vectorInit(const Eigen::VectorXd& v) {
  std::string s = "{";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + floatLiteral(v(i));
  return s + "}";
}

std::string signalKind(const std::string& signal, std::string& index) {
  const auto split = [&](const std::string& prefix) {
    index = std::to_string(std::stoi(signal.substr(prefix.size())) - 1);
  };
  if (signal.rfind("xhat", 0) == 0) { split("xhat"); return "OBSCTL_SIGNAL_XHAT"; }
  if (signal.rfind("x", 0) == 0) { split("x"); return "OBSCTL_SIGNAL_X"; }
  if (signal.rfind("u", 0) == 0) { split("u"); return "OBSCTL_SIGNAL_U"; }
  split("y");
  return "OBSCTL_SIGNAL_Y";
}

// OBSCTL_SCENARIO_<NAME> of common/obsctl_vocabulary.h for a scenario of its name table.
std::string scenarioMacro(const std::string& s) {
  noiseScenarioIndex(s);  // a name outside the table is a bug here: the spec was checked
  std::string macro = "OBSCTL_SCENARIO_";
  for (const char c : s) macro += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return macro;
}

// "#define NAME value" of a vocabulary macro: its name as written, its value from
// common/obsctl_vocabulary.h.
#define OBSCTL_VOCABULARY_LINE(name) "#define " #name " " << (name) << "\n"


// ---- the loop's hot path --------------------------------------------------------
// Its expressions are codegen/hot_path.hpp's, which the host also runs in process
// (codegen/double_loop.hpp): this writes their text.

void hotPath(std::ostringstream& h, const HotPath& hp) {
  const int n = hp.slots.n;
  h << "/* The loop's hot path: the products above spelled out with dt folded into the\n"
       " * constants, exact zeros skipped, and entries below a matrix's float resolution\n"
       " * (2^-24 of its largest magnitude) skipped too: rounding the matrix to float moves\n"
       " * every entry by that much already. The same code is the host reference, so both\n"
       " * run this discrete algorithm. */\n";
  h << "static inline void obsctl_hot_control(const obsctl_real xhat[OBSCTL_N], obsctl_real u[OBSCTL_M]) {\n  (void)xhat;\n";
  for (std::size_t j = 0; j < hp.control.size(); ++j) h << "  u[" << j << "] = " << hp.control[j].text() << ";\n";
  h << "}\n\n";

  h << "/* dt B u, shared by the plant and the observer; rows of B that are zero stay unset. */\n";
  h << "static inline void obsctl_hot_dt_bu(const obsctl_real u[OBSCTL_M], obsctl_real bu[OBSCTL_N]) {\n  (void)u;\n  (void)bu;\n";
  for (int i = 0; i < n; ++i)
    if (const auto& bu = hp.dtBu[static_cast<std::size_t>(i)]) h << "  bu[" << i << "] = " << bu->text() << ";\n";
  h << "}\n\n";

  h << "/* Euler step of the plant: out = x + dt (A x + B u + nf f(x)), bu = dt B u; nf scales f (noise).\n"
       " * Diagonal entries fold into (1 + dt a_ii), saving an addition per row. */\n";
  h << "static inline void obsctl_hot_euler_plant(const obsctl_real x[OBSCTL_N], const obsctl_real bu[OBSCTL_N], obsctl_real nf, obsctl_real out[OBSCTL_N]) {\n  (void)bu;\n  (void)nf;\n";
  for (int i = 0; i < n; ++i) h << "  out[" << i << "] = " << hp.plant[static_cast<std::size_t>(i)].text() << ";\n";
  h << "}\n\n";

  h << "/* Euler step of the observer: out = xhat + dt (A xhat + B u + f(xhat) + L e), bu = dt B u,\n"
       " * e = y - g(xhat, u). */\n";
  h << "static inline void obsctl_hot_euler_observer(const obsctl_real xhat[OBSCTL_N], const obsctl_real bu[OBSCTL_N], const obsctl_real e[OBSCTL_P], obsctl_real out[OBSCTL_N]) {\n  (void)bu;\n  (void)e;\n";
  for (int i = 0; i < n; ++i) h << "  out[" << i << "] = " << hp.observer[static_cast<std::size_t>(i)].text() << ";\n";
  h << "}\n\n";
}

// ---- noise scenarios (docs/method.md, The sampled loop and noise) ----------------------------------------
// The table is spec/noise_scenarios.hpp's; this turns it into the firmware's integer
// phase increments.

std::uint32_t turnsU32(double turns) {
  const double frac = turns - std::floor(turns);
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround(std::ldexp(frac, 32))) & 0xFFFFFFFFull);
}

// The frequency a sine of f Hz shows when sampled at rate: folded into [0, rate/2].
double aliased(double f, double rate) { return std::fabs(f - rate * std::round(f / rate)); }

// The header's comment lines for one scenario, without their " *   ": none for a scenario
// without noise.
std::vector<std::string> noiseCommentLines(const NoiseScenario& s, double rate) {
  char buf[160];
  if (s.amplitude == 0.0) return {};
  if (s.f0 == s.f1) {
    std::snprintf(buf, sizeof buf, "%-8s %3.0f%% at %g Hz on %s: applied at %g Hz", s.name.c_str(), 100 * s.amplitude, s.f0,
                  s.onF ? "y and f" : "y", aliased(s.f0, rate));
    return {buf};
  }
  std::vector<std::string> lines;
  std::snprintf(buf, sizeof buf, "%-8s %3.0f%% on %s, %g -> %g Hz linear over %g s, repeating: applied %g -> %g Hz,",
                s.name.c_str(), 100 * s.amplitude, s.onF ? "y and f" : "y", s.f0, s.f1, s.sweepSeconds, aliased(s.f0, rate),
                aliased(s.f1, rate));
  lines.push_back(buf);
  std::snprintf(buf, sizeof buf, "         passing 0 Hz at every multiple of %g Hz and %g Hz at every odd multiple of %g Hz",
                rate, rate / 2, rate / 2);
  lines.push_back(buf);
  return lines;
}

void writeNoiseScenarios(std::ostringstream& h, const Spec& spec) {
  const double rate = spec.firmware.rateHz;
  const std::vector<NoiseScenario> sc = obsctl::noiseScenarios(spec);
  h << "/* Noise scenarios, relative to the signal: y (and f where marked) times\n"
       " * (1 + a sin(2 pi phase)), the phase a u32 fraction of a turn advanced once per step\n"
       " * by an increment that itself grows by a fixed step during a sweep. Increments wrap\n"
       " * modulo one turn exactly as sampling at OBSCTL_RATE_HZ aliases the frequency; what\n"
       " * the loop applies is the aliased frequency:\n";
  for (const NoiseScenario& s : sc)
    for (const std::string& line : noiseCommentLines(s, rate)) h << " *   " << line << "\n";
  h << " * Fields: {a, applied to f too, phase increment at step 0, increment added per step\n"
       " * (whole units, then 2^-32 of a unit), steps before the sweep starts again (0: never)},\n"
       " * indexed by OBSCTL_SCENARIO_*. */\n";
  h << "#define OBSCTL_SCENARIO_COUNT " << sc.size() << "\n";
  h << "#define OBSCTL_NOISE_SCENARIOS {";
  const std::vector<NoisePhase> phases = noisePhases(spec);
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const NoisePhase& s = phases[i];
    h << (i ? ", " : "") << "{" << s.amplitude << ", " << (s.onF ? 1 : 0) << ", " << s.inc0 << "UL, " << s.dinc
      << "UL, " << s.dincFrac << "UL, " << s.steps << "UL}";
  }
  h << "}\n\n";
}

}  // namespace

std::vector<NoisePhase> noisePhases(const Spec& spec) {
  const double rate = spec.firmware.rateHz;
  std::vector<NoisePhase> out;
  for (const NoiseScenario& s : obsctl::noiseScenarios(spec)) {
    const auto steps = static_cast<std::uint32_t>(std::llround(s.sweepSeconds * rate));
    const bool sweep = s.f0 != s.f1;
    // The increment's own step in 2^-64 turns (whole and fraction), so the chirp's phase
    // stays within 2^-32 turn a step of the exact one instead of drifting quadratically.
    const double dturns = sweep ? (s.f1 - s.f0) / rate / steps : 0.0;
    const double dwhole = std::floor(std::ldexp(dturns, 32));
    out.push_back({floatLiteral(s.amplitude), s.onF, turnsU32(s.f0 / rate), static_cast<std::uint32_t>(dwhole),
                   turnsU32(std::ldexp(dturns, 32) - dwhole), sweep ? steps : 0u});
  }
  return out;
}

namespace {

std::string body(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, const Eigen::VectorXd* peaks) {
  const int n = spec.n();
  const int m = spec.m();
  std::ostringstream h;
  h << "#ifndef OBSCTL_GAINS_H\n#define OBSCTL_GAINS_H\n\n";
  h << "#include \"obsctl_real.h\"\n\n";
  h << "#define OBSCTL_SPEC_NAME \"" << cStringContent(spec.name) << "\"\n";
  h << "#define OBSCTL_SPEC_SHA256 \"" << spec.sha256 << "\"\n";
  h << "#define OBSCTL_SPEC_HASH_BYTES {";
  for (std::size_t i = 0; i < spec.sha256.size(); i += 2) h << (i ? ", " : "") << "0x" << spec.sha256.substr(i, 2) << "u";
  h << "}\n\n";
  h << "/* Dimensions: states, inputs, outputs. */\n";
  h << "#define OBSCTL_N " << n << "\n#define OBSCTL_M " << m << "\n#define OBSCTL_P " << spec.p() << "\n\n";

  const FirmwareSettings& fw = spec.firmware;
  h << "/* Loop: the firmware integrates the plant and the observer with step OBSCTL_DT. */\n";
  h << "#define OBSCTL_RATE_HZ " << static_cast<long>(fw.rateHz) << "UL\n";
  h << "#define OBSCTL_DT " << floatLiteral(1.0 / fw.rateHz) << "\n";
  h << OBSCTL_VOCABULARY_LINE(OBSCTL_INTEGRATOR_EULER) << OBSCTL_VOCABULARY_LINE(OBSCTL_INTEGRATOR_RK4);
  h << "#define OBSCTL_INTEGRATOR " << (fw.integrator == "rk4" ? "OBSCTL_INTEGRATOR_RK4" : "OBSCTL_INTEGRATOR_EULER") << "\n";
  h << "/* Which step the loop runs: the float one, or the fixed-point one below (when present).\n"
       " * A build may choose by defining OBSCTL_ARITHMETIC itself (the host references do). */\n";
  h << OBSCTL_VOCABULARY_LINE(OBSCTL_ARITHMETIC_FLOAT) << OBSCTL_VOCABULARY_LINE(OBSCTL_ARITHMETIC_FIXED);
  h << "#define OBSCTL_FIXED_AVAILABLE " << (peaks ? 1 : 0) << "\n";
  h << "#ifndef OBSCTL_ARITHMETIC\n#define OBSCTL_ARITHMETIC "
    << (fw.arithmetic == "fixed" ? "OBSCTL_ARITHMETIC_FIXED" : "OBSCTL_ARITHMETIC_FLOAT") << "\n#endif\n";
  h << "#define OBSCTL_BAUD " << fw.baud << "UL\n";
  h << "#define OBSCTL_DECIMATION " << fw.decimation << "u\n";
  h << OBSCTL_VOCABULARY_LINE(OBSCTL_SCENARIO_CLEAN) << OBSCTL_VOCABULARY_LINE(OBSCTL_SCENARIO_SINE140)
    << OBSCTL_VOCABULARY_LINE(OBSCTL_SCENARIO_SINE240) << OBSCTL_VOCABULARY_LINE(OBSCTL_SCENARIO_SWEEP);
  h << "#define OBSCTL_SCENARIO " << scenarioMacro(fw.scenario) << "\n\n";
  writeNoiseScenarios(h, spec);

  h << "/* Model and gains, as initialisers: xdot = A x + B u + f(x), y = g(x, u), u = -K xhat. */\n";
  h << "#define OBSCTL_A_INIT " << matrixInit(spec.A) << "\n";
  h << "#define OBSCTL_B_INIT " << matrixInit(spec.B) << "\n";
  h << "#define OBSCTL_K_INIT " << matrixInit(K) << "\n";
  h << "#define OBSCTL_L_INIT " << matrixInit(L) << "\n";
  h << "#define OBSCTL_X0_INIT " << vectorInit(spec.design.x0) << "\n";
  h << "#define OBSCTL_XHAT0_INIT " << vectorInit(spec.design.xhat0) << "\n\n";
  if (spec.truePlant) {
    h << "/* The emulated plant's own model ([plant.true]): the plant step integrates this A and\n"
         " * f with these parameters; the observer and the controller keep the design's above. */\n";
    h << "#define OBSCTL_PLANT_TRUE 1\n";
    h << "#define OBSCTL_PLANT_A_INIT " << matrixInit(spec.truePlant->A) << "\n";
    for (const auto& [name, value] : spec.truePlant->parameters)
      h << "/* plant parameter " << name << " = " << floatLiteral(value) << " (design " << floatLiteral(spec.parameters.at(name)) << ") */\n";
    h << "\n";
  }

  h << "/* PWM outputs: {pin, signal kind, signal index, value at duty 0, value at duty 255}. */\n";
  h << OBSCTL_VOCABULARY_LINE(OBSCTL_SIGNAL_X) << OBSCTL_VOCABULARY_LINE(OBSCTL_SIGNAL_XHAT)
    << OBSCTL_VOCABULARY_LINE(OBSCTL_SIGNAL_U) << OBSCTL_VOCABULARY_LINE(OBSCTL_SIGNAL_Y);
  h << "#define OBSCTL_PWM_COUNT " << fw.pwm.size() << "\n";
  h << "#define OBSCTL_PWM_CHANNELS {";
  for (std::size_t i = 0; i < fw.pwm.size(); ++i) {
    std::string index;
    const std::string kind = signalKind(fw.pwm[i].signal, index);
    h << (i ? ", " : "") << "{OBSCTL_PIN_" << fw.pwm[i].pin << ", " << kind << ", " << index << ", "
      << floatLiteral(fw.pwm[i].min) << ", " << floatLiteral(fw.pwm[i].max) << "}";
  }
  h << "}\n";
  h << "/* The same pins one by one, for the board's preprocessor checks (a pin on the tick's timer). */\n";
  for (std::size_t i = 0; i < fw.pwm.size(); ++i) h << "#define OBSCTL_PWM_PIN_" << i << " OBSCTL_PIN_" << fw.pwm[i].pin << "\n";
  h << "\n";

  symbolic::CodegenOptions xs;
  for (int i = 0; i < n; ++i) xs.variableNames.push_back("x[" + std::to_string(i) + "]");
  for (int i = 0; i < m; ++i) xs.variableNames.push_back("u[" + std::to_string(i) + "]");
  h << "/* f(x), from plant.f. */\n";
  h << "static inline void obsctl_model_f(const obsctl_real x[OBSCTL_N], obsctl_real out[OBSCTL_N]) {\n  (void)x;\n";
  for (int i = 0; i < n; ++i)
    h << "  out[" << i << "] = " << spec.f[static_cast<std::size_t>(i)].toC(xs) << ";  /* " << commentText(spec.fText[static_cast<std::size_t>(i)]) << " */\n";
  h << "}\n\n";
  const HotPath hp = codegen::hotPath(spec, K, L);
  h << "/* y = g(x, u), from plant.g. */\n";
  h << "static inline void obsctl_model_g(const obsctl_real x[OBSCTL_N], const obsctl_real u[OBSCTL_M], obsctl_real out[OBSCTL_P]) {\n  (void)x;\n  (void)u;\n";
  for (int i = 0; i < spec.p(); ++i)
    h << "  out[" << i << "] = " << hp.gOfX[static_cast<std::size_t>(i)].text() << ";  /* " << commentText(spec.gText[static_cast<std::size_t>(i)]) << " */\n";
  h << "}\n\n";
  hotPath(h, hp);
  if (peaks) h << fixedPointSection(spec, K, L, *peaks);
  h << "#endif /* OBSCTL_GAINS_H */\n";
  return h.str();
}

}  // namespace

symbolic::Expression dtTimesExpression(const Spec& spec, const std::string& text) {
  symbolic::SymbolTable table{{}, spec.parameters};
  for (int i = 1; i <= spec.n(); ++i) table.variables.push_back("x" + std::to_string(i));
  for (int i = 1; i <= spec.m(); ++i) table.variables.push_back("u" + std::to_string(i));
  const double rate = spec.firmware.rateHz;
  char dt[64];
  if (rate == std::floor(rate) && rate < 1e15) {
    std::snprintf(dt, sizeof dt, "(1/%.0f)", rate);
  } else {
    std::snprintf(dt, sizeof dt, "(%.17g)", 1.0 / rate);
  }
  return symbolic::Expression::parse(std::string(dt) + "*(" + text + ")", table);
}

std::string appliedNoise(const NoiseScenario& s, double rate) {
  std::string joined;
  for (const std::string& line : noiseCommentLines(s, rate)) joined += (joined.empty() ? "" : " ") + line;
  std::string squeezed;  // the comment aligns its columns; one space is enough here
  for (const char ch : joined)
    if (!(ch == ' ' && !squeezed.empty() && squeezed.back() == ' ')) squeezed += ch;
  while (!squeezed.empty() && squeezed.back() == ' ') squeezed.pop_back();
  return squeezed;
}

std::string floatLiteral(double value) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(value)));
  std::string s(buf);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s + "f";
}

std::string gainsHeader(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                        const Eigen::VectorXd* peaks, const std::vector<std::string>& caveats) {
  if (spec.firmware.arithmetic == "fixed" && !peaks)
    throw std::logic_error("gainsHeader: a fixed-point spec needs the state peaks");
  const std::string content = body(spec, K, L, peaks);
  std::ostringstream banner;
  banner << "/* Generated by obsctl " << OBSCTL_VERSION << " from " << commentText(spec.name) << ": do not edit.\n"
         << " * Regenerate with: obsctl synth SPEC -o DIR\n"
         << " * spec sha256:    " << spec.sha256 << "\n"
         << " * content sha256: " << sha256Hex(content) << "\n";
  for (const std::string& caveat : caveats) banner << " * CAVEAT: " << commentText(caveat) << "\n";
  banner << " */\n";
  return banner.str() + content;
}

}  // namespace obsctl::codegen
