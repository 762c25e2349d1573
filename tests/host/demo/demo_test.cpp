// obsctl demo with --elf, end to end on the real firmware (2 simulated seconds per
// scenario): exit 0, the four scenario folders with their CSVs, gnuplot scripts and
// non-empty PNGs, and one summary row per scenario with clean, bit-identical runs.
#include <gtest/gtest.h>

#include "../run_command.hpp"
#include "spec/noise_scenarios.hpp"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

namespace {

namespace fs = std::filesystem;

using obsctl::test::obsctl;
using obsctl::test::Outcome;

TEST(Demo, RunsTheWholePathOnTheFirmware) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF << " is not built (target obsctl_firmware)";
  const fs::path out = fs::path(OBSCTL_BINARY_DIR) / "demo_test" / "out";
  fs::remove_all(out);
  const Outcome r = obsctl("demo " OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml --audit " OBSCTL_SOURCE_DIR
                           "/specs/paper_gains.json --elf " OBSCTL_FIRMWARE_ELF " -o " + out.string() + " --seconds 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "gains.json"));
  EXPECT_NE(r.output.find("observer NOT certified"), std::string::npos) << "the paper's observer fails its audit";
  EXPECT_EQ(r.output.find("not yet part of this run"), std::string::npos);
  EXPECT_NE(r.output.find("everything is in " + out.string()), std::string::npos) << r.output;
  for (const std::string& scenario : obsctl::noiseScenarioNames()) {
    SCOPED_TRACE(scenario);
    const fs::path dir = out / scenario;
    for (const char* f : {"firmware.csv", "pins.csv", "reference.csv", "reference_float.csv"}) {
      ASSERT_TRUE(fs::exists(dir / f)) << f;
      EXPECT_GT(fs::file_size(dir / f), 0u) << f;
    }
    for (const char* plot : {"x1", "x2", "x3", "pwm"}) {
      const fs::path png = dir / (std::string(plot) + ".png"), gp = dir / (std::string(plot) + ".gp");
      ASSERT_TRUE(fs::exists(png)) << png;
      EXPECT_GT(fs::file_size(png), 1000u) << png;
      EXPECT_TRUE(fs::exists(gp)) << gp;
    }
    // | sine140 | 203 | 0 | 0 | 11527/11919/12290 | bit-identical (199 rows) | y2 7.73e-05 | 5 PNG |
    const std::regex row("\\| " + std::string(scenario) +
                         " +\\| [0-9]+ +\\| 0 +\\| 0 +\\| [0-9]+/[0-9]+/[0-9]+ +\\| bit-identical \\([0-9]+ rows\\) +\\| "
                         "[a-z]+[0-9]+ [0-9.]+e[-+][0-9]+ +\\| 5 PNG +\\|");
    EXPECT_TRUE(std::regex_search(r.output, row)) << r.output;
  }
  EXPECT_NE(r.output.find("| scenario | frames | overruns | drops | cycles min/median/max |"), std::string::npos);
}

}  // namespace
