// firmware.json: rendered from a FirmwareBuild, read back field for field, refused when
// damaged.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../test_specs.hpp"
#include "codegen/firmware_build.hpp"
#include "io/firmware_file.hpp"
#include "spec/input_error.hpp"
#include "util/sha256.hpp"

namespace obsctl {
namespace {

namespace fs = std::filesystem;

const Eigen::MatrixXd kK = (Eigen::MatrixXd(1, 4) << 1.5, 0.25, -2.0, 0.125).finished();
const Eigen::MatrixXd kL = (Eigen::MatrixXd(4, 2) << 10, 1, 2, 20, 0.5, 0.25, 3, 4).finished();

Spec fixedSpec() {
  return parseSpec(test::robotSpecText() + "[firmware]\narithmetic = \"fixed\"\n[[firmware.pwm]]\npin = \"D6\"\nsignal = \"xhat3\"\nmin = -2.0\nmax = 2.0\n",
                   "robot.toml");
}

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("obsctl-firmware-file-" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(FirmwareFile, RoundTripsTheBuild) {
  const Spec spec = fixedSpec();
  const Eigen::VectorXd peaks = Eigen::VectorXd::Constant(4, 0.75);
  const codegen::FirmwareBuild b = codegen::renderFirmwareBuild(spec, kK, kL, &peaks, {"a caveat"});
  const fs::path p = writeTemp("roundtrip.json", io::firmwareJson(b.firmware));
  const io::FirmwareFile f = io::readFirmwareFile(p.string());
  EXPECT_EQ(f.specSha256, spec.sha256);
  EXPECT_EQ(f.headerSha256, sha256Hex(b.header));
  EXPECT_EQ(f.n, 4);
  EXPECT_EQ(f.m, 1);
  EXPECT_EQ(f.p, 2);
  EXPECT_EQ(f.rateHz, 1000.0);
  EXPECT_EQ(f.arithmetic, "fixed");
  EXPECT_TRUE(f.fixedAvailable);
  ASSERT_EQ(f.pwm.size(), 1u);
  EXPECT_EQ(f.pwm[0].signal, "xhat3");
  EXPECT_EQ(f.pwm[0].min, -2.0);
  ASSERT_EQ(f.scenarios.size(), 4u);
  EXPECT_EQ(f.scenarios[1].name, "sine140");
  EXPECT_EQ(f.scenarios[1].applied, "sine140 10% at 140 Hz on y: applied at 140 Hz");
  EXPECT_EQ(f.scenarios[0].applied, "");
  ASSERT_EQ(f.signals.size(), 11u);
  EXPECT_EQ(f.signals[4].name, "xhat1");
  // A state format holds its peak times the headroom (0.75 * 2 < 2^1): 31 - 1 fractional bits.
  EXPECT_TRUE(f.signal("x1").format.fixed);
  EXPECT_EQ(f.signal("x1").format.frac, 30);
  EXPECT_EQ(f.signal("xhat1").format.frac, f.signal("x1").format.frac);
  EXPECT_EQ(f.signal("x1").format.value(1 << 29), 0.5);
  EXPECT_EQ(f.caveats, std::vector<std::string>{"a caveat"});
  EXPECT_EQ(f.x0, (std::vector<double>{0.5, 0.5, 0.5, 0.5}));
  EXPECT_FALSE(f.truePlant);
  fs::remove(p);
}

TEST(FirmwareFile, FloatBuildsStreamFloats) {
  const Spec spec = parseSpec(test::robotSpecText(), "robot.toml");
  const codegen::FirmwareBuild b = codegen::renderFirmwareBuild(spec, kK, kL, nullptr);
  for (const io::StreamedSignal& s : b.firmware.signals) EXPECT_FALSE(s.format.fixed) << s.name;
  EXPECT_EQ(b.firmware.signal("y2").format.value(3), 3.0);
  EXPECT_THROW(b.firmware.signal("z1"), std::out_of_range);
}

TEST(FirmwareFile, DamagedFilesNameTheField) {
  const Spec spec = parseSpec(test::robotSpecText(), "robot.toml");
  const std::string good = io::firmwareJson(codegen::renderFirmwareBuild(spec, kK, kL, nullptr).firmware);
  const auto reason = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path p = writeTemp("damaged.json", text);
    try {
      io::readFirmwareFile(p.string());
    } catch (const InputError& e) {
      fs::remove(p);
      return e.field() + ": " + e.reason();
    }
    fs::remove(p);
    return std::string("accepted");
  };
  EXPECT_EQ(reason("\"rate_hz\": 1000.0", "\"rate_hz\": 0.0"), "rate_hz: must be in 1..20000 Hz");
  EXPECT_EQ(reason("\"format_version\": 1", "\"format_version\": 2"), "format_version: this obsctl reads version 1");
  EXPECT_EQ(reason("\"obsctl-firmware\"", "\"obsctl-gains\""), "format: missing or not \"obsctl-firmware\": not a firmware.json");
  EXPECT_EQ(reason("\"number\": \"float\"", "\"number\": \"posit\""), "signals[1].number: 'posit' is not float or fixed");
  EXPECT_EQ(reason("\"decimation\": 10", "\"decimation\": 1.5"), "decimation: must be an integer");
  EXPECT_EQ(reason("\"x0\": [", "\"x0\": [1.0,"), "x0: must have 4 entries");
}

}  // namespace
}  // namespace obsctl
