#include "io/header_writer.hpp"

#include <cstdio>
#include <sstream>

#include "util/sha256.hpp"

#ifndef OBSCTL_VERSION
#define OBSCTL_VERSION "unknown"
#endif

namespace obsctl::io {
namespace {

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

std::string scenarioMacro(const std::string& s) {
  if (s == "sine140") return "OBSCTL_SCENARIO_SINE140";
  if (s == "sine240") return "OBSCTL_SCENARIO_SINE240";
  if (s == "sweep") return "OBSCTL_SCENARIO_SWEEP";
  return "OBSCTL_SCENARIO_CLEAN";
}

std::string body(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L) {
  const int n = spec.n();
  const int m = spec.m();
  std::ostringstream h;
  h << "#ifndef OBSCTL_GAINS_H\n#define OBSCTL_GAINS_H\n\n";
  h << "#include \"obsctl_real.h\"\n\n";
  h << "#define OBSCTL_SPEC_NAME \"" << spec.name << "\"\n";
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
  h << "#define OBSCTL_INTEGRATOR_EULER 0\n#define OBSCTL_INTEGRATOR_RK4 1\n";
  h << "#define OBSCTL_INTEGRATOR " << (fw.integrator == "rk4" ? "OBSCTL_INTEGRATOR_RK4" : "OBSCTL_INTEGRATOR_EULER") << "\n";
  h << "#define OBSCTL_BAUD " << fw.baud << "UL\n";
  h << "#define OBSCTL_DECIMATION " << fw.decimation << "u\n";
  h << "#define OBSCTL_SCENARIO_CLEAN 0\n#define OBSCTL_SCENARIO_SINE140 1\n#define OBSCTL_SCENARIO_SINE240 2\n#define OBSCTL_SCENARIO_SWEEP 3\n";
  h << "#define OBSCTL_SCENARIO " << scenarioMacro(fw.scenario) << "\n\n";

  h << "/* Model and gains, as initialisers: xdot = A x + B u + f(x), y = g(x, u), u = -K xhat. */\n";
  h << "#define OBSCTL_A_INIT " << matrixInit(spec.A) << "\n";
  h << "#define OBSCTL_B_INIT " << matrixInit(spec.B) << "\n";
  h << "#define OBSCTL_K_INIT " << matrixInit(K) << "\n";
  h << "#define OBSCTL_L_INIT " << matrixInit(L) << "\n";
  h << "#define OBSCTL_X0_INIT " << vectorInit(spec.design.x0) << "\n";
  h << "#define OBSCTL_XHAT0_INIT " << vectorInit(spec.design.xhat0) << "\n\n";

  h << "/* PWM outputs: {pin, signal kind, signal index, value at duty 0, value at duty 255}. */\n";
  h << "#define OBSCTL_SIGNAL_X 0\n#define OBSCTL_SIGNAL_XHAT 1\n#define OBSCTL_SIGNAL_U 2\n#define OBSCTL_SIGNAL_Y 3\n";
  h << "#define OBSCTL_PWM_COUNT " << fw.pwm.size() << "\n";
  h << "#define OBSCTL_PWM_CHANNELS {";
  for (std::size_t i = 0; i < fw.pwm.size(); ++i) {
    std::string index;
    const std::string kind = signalKind(fw.pwm[i].signal, index);
    h << (i ? ", " : "") << "{OBSCTL_PIN_" << fw.pwm[i].pin << ", " << kind << ", " << index << ", "
      << floatLiteral(fw.pwm[i].min) << ", " << floatLiteral(fw.pwm[i].max) << "}";
  }
  h << "}\n\n";

  symbolic::CodegenOptions xs;
  for (int i = 0; i < n; ++i) xs.variableNames.push_back("x[" + std::to_string(i) + "]");
  for (int i = 0; i < m; ++i) xs.variableNames.push_back("u[" + std::to_string(i) + "]");
  h << "/* f(x), from plant.f. */\n";
  h << "static inline void obsctl_model_f(const obsctl_real x[OBSCTL_N], obsctl_real out[OBSCTL_N]) {\n  (void)x;\n";
  for (int i = 0; i < n; ++i)
    h << "  out[" << i << "] = " << spec.f[static_cast<std::size_t>(i)].toC(xs) << ";  /* " << spec.fText[static_cast<std::size_t>(i)] << " */\n";
  h << "}\n\n";
  h << "/* y = g(x, u), from plant.g. */\n";
  h << "static inline void obsctl_model_g(const obsctl_real x[OBSCTL_N], const obsctl_real u[OBSCTL_M], obsctl_real out[OBSCTL_P]) {\n  (void)x;\n  (void)u;\n";
  for (int i = 0; i < spec.p(); ++i)
    h << "  out[" << i << "] = " << spec.g[static_cast<std::size_t>(i)].toC(xs) << ";  /* " << spec.gText[static_cast<std::size_t>(i)] << " */\n";
  h << "}\n\n#endif /* OBSCTL_GAINS_H */\n";
  return h.str();
}

}  // namespace

std::string floatLiteral(double value) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(static_cast<float>(value)));
  std::string s(buf);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s + "f";
}

std::string gainsHeader(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L) {
  const std::string content = body(spec, K, L);
  std::ostringstream banner;
  banner << "/* Generated by obsctl " << OBSCTL_VERSION << " from " << spec.name << ": do not edit.\n"
         << " * Regenerate with: obsctl synth SPEC -o DIR\n"
         << " * spec sha256:    " << spec.sha256 << "\n"
         << " * content sha256: " << sha256Hex(content) << "\n */\n";
  return banner.str() + content;
}

}  // namespace obsctl::io
