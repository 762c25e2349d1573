// The fixed-point part of the generated header: the spec setting that selects it, the
// state formats against the peaks they are sized from, determinism, and the plants and
// settings the fixed step refuses (one line naming firmware.arithmetic and the reason).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <regex>
#include <stdexcept>

#include "../test_specs.hpp"
#include "codegen/fixed_point_writer.hpp"
#include "codegen/header_writer.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"

namespace obsctl {
namespace {

Eigen::MatrixXd someK() { return (Eigen::MatrixXd(1, 4) << 0.4961, 0.485, 0.5188, 0.4265).finished(); }
Eigen::MatrixXd someL() { return (Eigen::MatrixXd(4, 2) << 91.28, 0.0, 61.92, 0.0, 103.0, 0.0, 101.6, 0.0).finished(); }

Spec fixedRobot(const std::string& from = "", const std::string& to = "") {
  const std::string text = (from.empty() ? test::robotSpecText() : test::robotWith(from, to)) +
                           "[firmware]\nrate_hz = 5000\narithmetic = \"fixed\"\n";
  return parseSpec(text, "robot.toml");
}

// The C list the header spells a format list in: {30, 29}.
std::string cList(const std::vector<int>& v) {
  std::string out = "{";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
  return out + "}";
}

TEST(FixedHeader, SelectsTheFixedStepAndSizesEachStateForItsPeakWithHeadroom) {
  const Spec spec = fixedRobot();
  const Eigen::VectorXd peaks = (Eigen::VectorXd(4) << 0.5, 0.9, 0.3, 3.0).finished();
  const std::string h = codegen::gainsHeader(spec, someK(), someL(), &peaks);
  EXPECT_NE(h.find("#define OBSCTL_ARITHMETIC OBSCTL_ARITHMETIC_FIXED"), std::string::npos);
  EXPECT_NE(h.find("#define OBSCTL_FIXED_AVAILABLE 1"), std::string::npos);
  EXPECT_EQ(h, codegen::gainsHeader(fixedRobot(), someK(), someL(), &peaks)) << "deterministic";
  // The formats as the generator chose them (what firmware.json carries), and the header
  // spells the same ones.
  const codegen::FixedPointStep step = codegen::fixedPointStep(spec, someK(), someL(), peaks);
  const std::vector<int>& x = step.xFrac;
  ASSERT_EQ(x.size(), 4u) << h;
  EXPECT_NE(h.find("#define OBSCTL_FX_X_FRAC " + cList(step.xFrac) + "\n"), std::string::npos);
  EXPECT_NE(h.find("#define OBSCTL_FX_U_FRAC " + cList(step.uFrac) + "\n"), std::string::npos);
  EXPECT_NE(h.find("#define OBSCTL_FX_Y_FRAC " + cList(step.yFrac) + "\n"), std::string::npos);
  EXPECT_NE(h.find(step.section), std::string::npos);
  for (int i = 0; i < 4; ++i) {
    const double limit = std::ldexp(1.0, 31 - x[static_cast<std::size_t>(i)]);
    // Holds the peak times the headroom, and is the finest format that does (up to the
    // cap of 30 fractional bits).
    EXPECT_GE(limit, codegen::kFixedHeadroom * peaks(i)) << i;
    if (x[static_cast<std::size_t>(i)] < codegen::kFixedMaxFrac) {
      EXPECT_LT(limit / 2, codegen::kFixedHeadroom * peaks(i)) << i;
    }
  }
  EXPECT_EQ(x[3], 28) << "peak 3 with headroom 2 is 6, and needs a format of +-2^3";
  EXPECT_EQ(step.yFrac.size(), 2u);
  EXPECT_NE(h.find("obsctl_fx_hot_euler_observer"), std::string::npos);
  // L's zero second column keeps sin(2 xhat2) out of the observer rows.
  const std::string observer = h.substr(h.find("obsctl_fx_hot_euler_observer"));
  EXPECT_EQ(observer.find("e[1]"), std::string::npos) << observer;
}

// A product from memory names its operand as array and index: "x, 2" for x[2].
std::string inMemory(const std::string& element) {
  const std::size_t open = element.find('[');
  return element.substr(0, open) + ", " + element.substr(open + 1, element.size() - open - 2);
}

// The multiply each read of operand (say "x, 2" or "x[2]") is an argument of.
std::vector<std::string> productsOf(const std::string& header, const std::string& operand) {
  std::vector<std::string> names;
  for (std::size_t at = header.find(operand); at != std::string::npos; at = header.find(operand, at + 1)) {
    if (at > 0 && (std::isalnum(static_cast<unsigned char>(header[at - 1])) || header[at - 1] == '_' || header[at - 1] == '&')) continue;
    int depth = 0;
    std::size_t open = at;
    while (open-- > 0) {
      if (header[open] == ')') ++depth;
      if (header[open] == '(' && depth-- == 0) break;
    }
    std::size_t name = open;
    while (name > 0 && (std::isalnum(static_cast<unsigned char>(header[name - 1])) || header[name - 1] == '_')) --name;
    names.push_back(header.substr(name, open - name));
  }
  return names;
}

TEST(FixedHeader, ReadsAStatesTop16BitsOnlyWhereItsResolutionAllows) {
  // x3's format is capped at 30 fractional bits: its top 16 bits step by 2^-14, too coarse
  // against a peak of 0.01 (half a step is 3e-3 of it, the bound is 2^-13), so its products
  // keep 24 bits; x1's peak of 0.5 in the same format allows 16.
  const Eigen::VectorXd peaks = (Eigen::VectorXd(4) << 0.5, 0.9, 0.01, 3.0).finished();
  const std::string h = codegen::fixedPointSection(fixedRobot(), someK(), someL(), peaks);
  for (const char* state : {"x[0]", "xhat[0]"}) {
    const std::vector<std::string> uses = productsOf(h, inMemory(state));
    ASSERT_FALSE(uses.empty()) << state;
    for (const std::string& f : uses) EXPECT_TRUE(f == "obsctl_fx_mac16_at" || f == "obsctl_fx_msc16_at") << state << " in " << f;
  }
  for (const char* state : {"x[2]", "xhat[2]"}) {
    const std::vector<std::string> uses = productsOf(h, inMemory(state));
    ASSERT_FALSE(uses.empty()) << state;
    for (const std::string& f : uses) EXPECT_TRUE(f == "obsctl_fx_mac_at" || f == "obsctl_fx_msc_at") << state << " in " << f;
    // sin(x3)'s argument as well, and the sine of a state that small is not narrowed either.
    for (const std::string& f : productsOf(h, state)) {
      if (f != "obsctl_fx_add_sat") {
        EXPECT_EQ(f, "obsctl_fx_mul") << state;
      }
    }
  }
  EXPECT_EQ(h.find("obsctl_fx_mulu16"), std::string::npos) << h;
  // The innovation keeps 24 bits: its format is sized for the proven bound, not its peak.
  // (A value, not read from memory: its bytes are loaded once for every row.)
  const std::vector<std::string> innovation = productsOf(h, "e[0]");
  EXPECT_EQ(innovation.size(), 4u) << h;
  for (const std::string& f : innovation) EXPECT_EQ(f, "obsctl_fx_mulu") << h;
}

TEST(FixedHeader, AFloatSpecHasNoFixedStepUnlessAskedFor) {
  const Spec spec = parseSpec(test::robotSpecText(), "robot.toml");
  EXPECT_EQ(spec.firmware.arithmetic, "float");
  const std::string h = codegen::gainsHeader(spec, someK(), someL());
  EXPECT_NE(h.find("#define OBSCTL_ARITHMETIC OBSCTL_ARITHMETIC_FLOAT"), std::string::npos);
  EXPECT_NE(h.find("#define OBSCTL_FIXED_AVAILABLE 0"), std::string::npos);
  EXPECT_EQ(h.find("obsctl_fx_hot"), std::string::npos);
  EXPECT_THROW(codegen::gainsHeader(fixedRobot(), someK(), someL()), std::logic_error) << "a fixed spec needs its peaks";
}

TEST(FixedHeader, RefusesWhatTheFixedStepCannotCompute) {
  const Eigen::VectorXd peaks = Eigen::VectorXd::Constant(4, 0.5);
  try {
    codegen::fixedPointSection(fixedRobot("\"gamma*sin(x3)\"", "\"x1*x3\""), someK(), someL(), peaks);
    ADD_FAILURE() << "a product of states was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "firmware.arithmetic");
    EXPECT_NE(e.reason().find("plant.f[4]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(codegen::fixedPointSection(fixedRobot("\"gamma*sin(x3)\"", "\"tanh(x3)\""), someK(), someL(), peaks),
               InputError);
  // A step so long that an increment can pass its state's whole format.
  const std::string slow = test::robotSpecText() + "[firmware]\nrate_hz = 2\narithmetic = \"fixed\"\n";
  EXPECT_THROW(codegen::fixedPointSection(parseSpec(slow, "slow.toml"), someK(), someL(), peaks), InputError);
}

TEST(FixedSpec, TheSettingIsCheckedWhereItIsRead) {
  const std::string base = test::robotSpecText() + "[firmware]\n";
  EXPECT_THROW(parseSpec(base + "arithmetic = \"double\"\n", "a.toml"), InputError);
  try {
    parseSpec(base + "integrator = \"rk4\"\narithmetic = \"fixed\"\n", "a.toml");
    ADD_FAILURE() << "rk4 with the fixed step was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "firmware.arithmetic");
  }
  EXPECT_EQ(parseSpec(base + "arithmetic = \"fixed\"\n", "a.toml").firmware.arithmetic, "fixed");
}

}  // namespace
}  // namespace obsctl
