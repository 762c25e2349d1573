#include <gtest/gtest.h>

#include "../test_specs.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"

namespace obsctl {
namespace {

using test::robotSpecText;
using test::robotWith;

// Expects an InputError whose message contains every fragment.
void expectError(const std::string& text, std::initializer_list<std::string> fragments) {
  try {
    parseSpec(text, "t.toml");
    FAIL() << "no error for spec:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("t.toml", 0), 0U) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    for (const auto& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "missing '" << f << "' in: " << what;
  }
}

TEST(Spec, ReadsTheRobot) {
  const Spec s = parseSpec(robotSpecText(), "t.toml");
  EXPECT_EQ(s.n(), 4);
  EXPECT_EQ(s.m(), 1);
  EXPECT_EQ(s.p(), 2);
  EXPECT_DOUBLE_EQ(s.A(1, 0), -48.6);
  EXPECT_DOUBLE_EQ(s.design.Q(2, 2), 0.001);
  EXPECT_DOUBLE_EQ(s.design.Q(0, 1), 0.0);
  EXPECT_EQ(s.stateNames[3], "x4");
  EXPECT_EQ(s.firmware.rateHz, 1000.0);
  EXPECT_EQ(s.sha256.size(), 64U);
}

TEST(Spec, ShippedSpecLoads) {
  const Spec s = loadSpec(OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml");
  EXPECT_EQ(s.name, "flexible_joint");
  EXPECT_EQ(s.firmware.pwm.size(), 4U);
  EXPECT_EQ(s.firmware.pwm[2].signal, "x3");
}

TEST(Spec, ParametersReachExpressionsAndMatrices) {
  const Spec s = parseSpec(robotWith("[0.0], [1.0], [0.0], [0.5]", "[0.0], [\"gamma/3.33\"], [0.0], [0.5]"), "t.toml");
  EXPECT_DOUBLE_EQ(s.B(1, 0), 1.0);
  const Spec o = parseSpec(robotSpecText(), "t.toml", {{"gamma", 333.0}});
  EXPECT_NEAR(o.f[3].evaluate({0, 0, 1.0, 0, 0}), 333.0 * std::sin(1.0), 1e-9);
  EXPECT_NE(o.sha256, parseSpec(robotSpecText(), "t.toml").sha256) << "an override must change the hash";
}

TEST(Spec, MalformedTomlNamesLineAndColumn) { expectError(robotWith("K_max = 100.0", "K_max = = 1"), {"t.toml:", "malformed TOML"}); }
TEST(Spec, WrongDimensions) {
  expectError(robotWith("[0.0, 0.0, -22.0, 1.0]", "[0.0, -22.0, 1.0]"), {"plant.A[3]", "3 entries, expected 4"});
  expectError(robotWith("[[0.0], [1.0], [0.0], [0.5]]", "[[0.0], [1.0], [0.5]]"), {"plant.B", "3 rows, expected 4"});
  expectError(robotWith("f = [\"0\", \"0\", \"0\", ", "f = [\"0\", \"0\", "), {"plant.f", "3 entries, expected 4"});
  expectError(robotWith("x0 = [0.5, 0.5, 0.5, 0.5]", "x0 = [0.5]"), {"design.x0", "expected 4"});
  expectError(robotWith("S = [[0.1], [0.1], [0.1], [0.1]]", "S = [[0.1, 0.2], [0.1, 0.2], [0.1, 0.2], [0.1, 0.2]]"), {"design.S"});
}
TEST(Spec, NonFiniteNumbers) {
  expectError(robotWith("K_max = 100.0", "K_max = inf"), {"design.K_max", "finite"});
  expectError(robotWith("[-10.0, 1.0", "[nan, 1.0"), {"plant.A[1][1]", "finite"});
}
TEST(Spec, UnknownSymbols) {
  expectError(robotWith("gamma*sin(x3)", "gamma*sin(x9)"), {"plant.f[4]", "x9"});
  expectError(robotWith("gamma*sin(x3)", "beta*sin(x3)"), {"plant.f[4]", "beta"});
  expectError(robotWith("gamma*sin(x3)", "gamma*sin(x3) + u1"), {"plant.f[4]", "input"});
}
TEST(Spec, UnknownKeysAreRefused) { expectError(robotWith("K_max", "Kmax = 1\nK_max"), {"design.Kmax", "unknown key"}); }
TEST(Spec, MissingFields) {
  expectError(robotWith("L_max = 200.0", ""), {"design.L_max", "missing"});
  expectError(robotWith("g = [\"x1\", \"sin(2*x2)\"]", ""), {"plant.g", "missing"});
}
TEST(Spec, BoxMustContainTheOrigin) {
  expectError(robotWith("[design]", "box = { lo = [0.1, -1, -1, -1], hi = [1, 1, 1, 1] }\n[design]"), {"plant.box", "origin"});
}
TEST(Spec, PwmSignalsAreChecked) {
  expectError(robotSpecText() + "[firmware]\n[[firmware.pwm]]\npin = \"D6\"\nsignal = \"x7\"\nmin = 0\nmax = 1\n",
              {"firmware.pwm[1].signal", "x7"});
  expectError(robotSpecText() + "[firmware]\n[[firmware.pwm]]\npin = \"D9\"\nsignal = \"x1\"\nmin = 0\nmax = 1\n",
              {"firmware.pwm[1].pin", "D9"});
}
TEST(Spec, MissingFileIsInputError) { EXPECT_THROW(loadSpec("/nonexistent/spec.toml"), InputError); }

}  // namespace
}  // namespace obsctl
