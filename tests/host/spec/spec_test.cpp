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
// docs/spec.md: later parameters may use earlier ones, in the file's order (toml++ keeps
// keys sorted, which would evaluate "a" before "z").
TEST(Spec, ParametersAreEvaluatedInFileOrder) {
  const Spec s = parseSpec(robotWith("gamma = 3.33", "z = 2\na = \"z*3\"\ngamma = \"a/2\""), "t.toml");
  EXPECT_EQ(s.parameters.at("a"), 6.0);
  EXPECT_EQ(s.parameters.at("gamma"), 3.0);
  expectError(robotWith("gamma = 3.33", "a = \"z*3\"\nz = 2\ngamma = 1"), {"parameters.a", "unknown symbol 'z'"});
  // An override stands where its parameter stands: those below see it.
  const Spec o = parseSpec(robotWith("gamma = 3.33", "z = 2\na = \"z*3\"\ngamma = 1"), "t.toml", {{"z", 5.0}});
  EXPECT_EQ(o.parameters.at("a"), 15.0);
}
TEST(Spec, NumbersAreRangeChecked) {
  expectError(robotWith("B = [[0.0], [1.0]", "B = [[0.0], [1e308]"), {"plant.B[2][1]", "magnitude"});
  expectError(robotWith("S = [[0.1]", "S = [[4294967296]"), {"design.S[1][1]", "magnitude"});
  expectError(robotWith("gamma = 3.33", "gamma = \"1e10\""), {"parameters.gamma", "magnitude"});
  expectError(robotSpecText() + "[firmware]\nrate_hz = 1e9\n", {"firmware.rate_hz", "1..20000"});
  expectError(robotSpecText() + "[firmware]\nrate_hz = 999.5\n", {"firmware.rate_hz", "integer"});
  expectError(robotSpecText() + "[firmware]\nbaud = 1e300\n", {"firmware.baud"});
  expectError(robotSpecText() + "[firmware]\n[[firmware.pwm]]\npin = \"D6\"\nsignal = \"x4294967296\"\nmin = 0\nmax = 1\n",
              {"firmware.pwm[1].signal", "not a signal"});
  EXPECT_THROW(parseSpec(robotSpecText(), "t.toml", {{"gamma", 1e300}}), InputError);
}
TEST(Spec, ExpressionDepthAndLengthAreBounded) {
  const auto nested = [](const std::string& open, const std::string& close, int depth) {
    std::string s;
    for (int i = 0; i < depth; ++i) s += open;
    s += "x3";
    for (int i = 0; i < depth; ++i) s += close;
    return s;
  };
  // 64 levels are fine, 65 are not, and neither are thousands (which overflowed GiNaC's stack).
  EXPECT_NO_THROW(parseSpec(robotWith("gamma*sin(x3)", "gamma*" + nested("(", ")", 63)), "t.toml"));
  expectError(robotWith("gamma*sin(x3)", "gamma*" + nested("(", ")", 65)), {"plant.f[4]", "nested deeper than 64"});
  expectError(robotWith("gamma*sin(x3)", nested("(", ")", 4000)), {"plant.f[4]", "nested deeper"});
  expectError(robotWith("gamma*sin(x3)", nested("-", "", 9000)), {"plant.f[4]", "nested deeper"});
  expectError(robotWith("gamma*sin(x3)", nested("sin(", ")", 1500)), {"plant.f[4]", "nested deeper"});
  expectError(robotWith("gamma = 3.33", "gamma = \"" + nested("(", ")", 4000) + "\""), {"parameters.gamma", "nested"});
  std::string sum = "x3";
  while (sum.size() <= 10000) sum += "+x3";
  expectError(robotWith("gamma*sin(x3)", sum), {"plant.f[4]", "longer than 10000"});
}
TEST(Spec, NamesHoldNoControlCharacters) {
  expectError(robotWith("name = \"robot\"", "name = \"a\\n#error x\""), {"name", "control characters"});
  expectError(robotWith("name = \"robot\"", "name = \"" + std::string(300, 'n') + "\""), {"name", "longer than 200"});
  // Quotes, backslashes and comment ends are text, escaped where they are written.
  EXPECT_EQ(parseSpec(robotWith("name = \"robot\"", "name = 'a */ \" \\ ?\?/'"), "t.toml").name, "a */ \" \\ ?\?/");
}
TEST(Spec, MessagesAreOneLine) {
  expectError(robotWith("K_max = 100.0", "\"K\\nmax\" = 1\nK_max = 100.0"), {"design.K\\x0amax", "unknown key"});
}
TEST(Spec, MissingFileIsInputError) { EXPECT_THROW(loadSpec("/nonexistent/spec.toml"), InputError); }

}  // namespace
}  // namespace obsctl
