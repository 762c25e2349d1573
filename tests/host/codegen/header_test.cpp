#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "../test_specs.hpp"
#include "codegen/header_writer.hpp"
#include "spec/spec.hpp"

namespace obsctl {
namespace {

Eigen::MatrixXd someK() { return (Eigen::MatrixXd(1, 4) << -40.0473, -17.8391, -6.6076, 42.08).finished(); }
Eigen::MatrixXd someL() {
  return (Eigen::MatrixXd(4, 2) << 0.0495, -1.8578, 0.0385, 21.3563, -0.0259, -3.0453, -0.0505, -3.0309).finished();
}

TEST(FloatLiteral, RoundTripsInFloatAndIsValidC) {
  EXPECT_EQ(codegen::floatLiteral(2.0), "2.0f");
  EXPECT_EQ(codegen::floatLiteral(-0.5), "-0.5f");
  EXPECT_EQ(codegen::floatLiteral(3.33), "3.32999992f");
  EXPECT_EQ(codegen::floatLiteral(1e-5), "9.99999975e-06f");
  for (const double v : {3.33, -48.6, 1e-7, 12345.678, 0.1, 1.0 / 3.0}) {
    const std::string lit = codegen::floatLiteral(v);
    EXPECT_EQ(std::strtof(lit.c_str(), nullptr), static_cast<float>(v)) << lit;
  }
}

// The robot with the float step: these tests are about the float header (the shipped spec
// selects the fixed-point step, whose header needs the state peaks: fixed_header_test).
Spec floatRobotSpec() {
  Spec spec = loadSpec(OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml");
  spec.firmware.arithmetic = "float";
  return spec;
}

TEST(Header, IsDeterministicAndCarriesTheBanner) {
  const Spec spec = floatRobotSpec();
  const std::string a = codegen::gainsHeader(spec, someK(), someL());
  const std::string b = codegen::gainsHeader(floatRobotSpec(), someK(), someL());
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("do not edit"), std::string::npos);
  EXPECT_NE(a.find(spec.sha256), std::string::npos);
  EXPECT_NE(a.find("#define OBSCTL_N 4"), std::string::npos);
  EXPECT_NE(a.find("OBSCTL_SIN(x[2])"), std::string::npos) << a;
  EXPECT_NE(a.find("-40.0472984f"), std::string::npos) << a;
  EXPECT_NE(codegen::gainsHeader(spec, 2 * someK(), someL()), a) << "different gains, different header";
}

// Compiles the header with a C compiler into an object, as the firmware and the host reference will.
int compileWith(const std::string& compiler, const std::string& flags, const std::string& header) {
  const std::string dir = OBSCTL_BINARY_DIR "/header_test_" + compiler;
  std::system(("mkdir -p " + dir).c_str());
  std::ofstream(dir + "/obsctl_gains.h") << header;
  std::ofstream(dir + "/use.c") << "#include \"obsctl_gains.h\"\n"
                                   "#define OBSCTL_PIN_D3 3\n#define OBSCTL_PIN_D5 5\n#define OBSCTL_PIN_D6 6\n#define OBSCTL_PIN_D11 11\n"
                                   "typedef struct { int pin, kind, index; float lo, hi; } channel;\n"
                                   "static const channel channels[OBSCTL_PWM_COUNT] = OBSCTL_PWM_CHANNELS;\n"
                                   "static const float K[OBSCTL_M][OBSCTL_N] = OBSCTL_K_INIT;\n"
                                   "static const float L[OBSCTL_N][OBSCTL_P] = OBSCTL_L_INIT;\n"
                                   "static const float A[OBSCTL_N][OBSCTL_N] = OBSCTL_A_INIT;\n"
                                   "static const unsigned char hash[32] = OBSCTL_SPEC_HASH_BYTES;\n"
                                   "float use(void) { obsctl_real x[OBSCTL_N] = OBSCTL_X0_INIT, f[OBSCTL_N], u[OBSCTL_M] = {0}, y[OBSCTL_P];\n"
                                   "  obsctl_model_f(x, f); obsctl_model_g(x, u, y);\n"
                                   "  return f[3] + y[1] + K[0][0] + L[0][0] + A[0][0] + channels[0].lo + hash[0]; }\n";
  const std::string cmd = compiler + " " + flags + " -std=c11 -Wall -Wextra -Werror -I" OBSCTL_SOURCE_DIR "/common -I" + dir +
                          " -c " + dir + "/use.c -o " + dir + "/use.o";
  return std::system(cmd.c_str());
}

TEST(Header, CompilesWithHostGccInFloatAndDouble) {
  const std::string h = codegen::gainsHeader(floatRobotSpec(), someK(), someL());
  EXPECT_EQ(compileWith("gcc", "", h), 0);
  EXPECT_EQ(compileWith("gcc", "-DOBSCTL_REAL_DOUBLE", h), 0);
}

TEST(Header, CompilesWithAvrGcc) {
  ASSERT_EQ(std::system("avr-gcc --version > /dev/null 2>&1"), 0) << "avr-gcc missing: run scripts/install-deps.sh";
  const std::string h = codegen::gainsHeader(floatRobotSpec(), someK(), someL());
  EXPECT_EQ(compileWith("avr-gcc", "-mmcu=atmega328p -Os", h), 0);
}

// The firmware's hot path: dt folded in, zeros and sub-resolution entries left out,
// the diagonal folded into 1 + dt a_ii; the noise scenarios; the PWM pins one by one.
TEST(Header, SpellsOutTheHotPathWithDtFolded) {
  const Spec spec = floatRobotSpec();
  Eigen::MatrixXd L = someL();
  L(0, 1) = 1e-13;  // like the solver's structural zeros: far below float resolution of L
  const std::string h = codegen::gainsHeader(spec, someK(), L);
  // x1' = x1 + dt (-10 x1 + x2): diagonal folded, dt * 1 = 0.001.
  EXPECT_NE(h.find("out[0] = (0.99000001f * x[0]) + (0.00100000005f * x[1]);"), std::string::npos) << h;
  // gamma * sin(x3) with dt folded into one literal; the plant's noise factor on f.
  EXPECT_NE(h.find("(nf * (0.00333f * OBSCTL_SIN(x[2])))"), std::string::npos) << h;
  EXPECT_NE(h.find("(0.00333f * OBSCTL_SIN(xhat[2]))"), std::string::npos) << h;
  // dt L e: 0.0495 * 0.001 kept, the 1e-13 entry of row 1 dropped, the other rows keep e[1].
  EXPECT_NE(h.find("(0.00100000005f * xhat[1]) + (4.94999986e-05f * e[0]);"), std::string::npos) << h;
  EXPECT_EQ(h.find("e-16f * e[1]"), std::string::npos) << h;
  EXPECT_NE(h.find("(0.0213562995f * e[1])"), std::string::npos) << h;
  // Zero entries of A (x1' has no x3 term) and of B (rows 1 and 3) are skipped.
  EXPECT_EQ(h.find("* x[2]) + (0.00100000005f * x[1])"), std::string::npos);
  EXPECT_NE(h.find("bu[1] = (0.00100000005f * u[0]);"), std::string::npos) << h;
  EXPECT_EQ(h.find("bu[0] ="), std::string::npos) << h;
  // u = -K xhat with the sign folded in.
  EXPECT_NE(h.find("u[0] = (40.0472984f * xhat[0])"), std::string::npos) << h;
}

TEST(Header, CarriesTheNoiseScenariosAndPwmPins) {
  const Spec spec = floatRobotSpec();
  const std::string h = codegen::gainsHeader(spec, someK(), someL());
  EXPECT_NE(h.find("#define OBSCTL_SCENARIO_COUNT 4"), std::string::npos);
  // 140 Hz at 1 kHz: 0.14 turn a step; the sweep from 0.55 turn, +3250 Hz over 10000 steps.
  EXPECT_NE(h.find("{0.100000001f, 0, 601295421UL, 0UL, 0UL, 0UL}"), std::string::npos) << h;
  EXPECT_NE(h.find("{0.449999988f, 1, 2362232013UL, 1395864UL, "), std::string::npos) << h;
  EXPECT_NE(h.find("10000UL}}"), std::string::npos) << h;
  EXPECT_NE(h.find("applied 450 -> 200 Hz"), std::string::npos) << h;
  EXPECT_NE(h.find("#define OBSCTL_PWM_PIN_0 OBSCTL_PIN_D6"), std::string::npos);
  EXPECT_NE(h.find("#define OBSCTL_PWM_PIN_3 OBSCTL_PIN_D3"), std::string::npos);
}

}  // namespace
}  // namespace obsctl
