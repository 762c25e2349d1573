// The obsctl executable end to end: exit codes, messages, and files left behind.
#include <gtest/gtest.h>

#include "../run_command.hpp"
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "../test_specs.hpp"

namespace {

namespace fs = std::filesystem;

using obsctl::test::obsctl;
using obsctl::test::Outcome;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(OBSCTL_BINARY_DIR) / "cli_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string write(const fs::path& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

const std::string kSpec = OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml";

TEST(Cli, SynthWritesCertifiedGainsAndHeader) {
  const fs::path dir = scratch("synth");
  const Outcome r = obsctl("synth " + kSpec + " -o " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("CERTIFIED"), std::string::npos);
  EXPECT_NE(r.output.find("indefinite"), std::string::npos) << "the paper's M must be flagged";
  EXPECT_TRUE(fs::exists(dir / "out/gains.json"));
  EXPECT_TRUE(fs::exists(dir / "out/obsctl_gains.h"));
  std::ifstream json(dir / "out/gains.json");
  const std::string text((std::istreambuf_iterator<char>(json)), {});
  for (const char* key : {"\"certified\": true", "\"K\"", "\"L\"", "\"Pc\"", "\"P0\"", "\"cost_bound\"", "\"min_margin\"",
                          "\"vertices\"", "\"solver\"", "\"spec_sha256\"", "\"version\"", "\"iterations\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  // The synthesised gains pass the independent audit, with their own certificate.
  const Outcome v = obsctl("verify " + kSpec + " --gains " + (dir / "out/gains.json").string());
  EXPECT_EQ(v.code, 0) << v.output;
}

TEST(Cli, SynthIsDeterministic) {
  const fs::path dir = scratch("determinism");
  ASSERT_EQ(obsctl("synth " + kSpec + " -o " + (dir / "a").string()).code, 0);
  ASSERT_EQ(obsctl("synth " + kSpec + " -o " + (dir / "b").string()).code, 0);
  std::ifstream a(dir / "a/obsctl_gains.h"), b(dir / "b/obsctl_gains.h");
  const std::string ha((std::istreambuf_iterator<char>(a)), {}), hb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ha, hb);
  EXPECT_FALSE(ha.empty());
  // gains.json too: obsctl report hashes the firmware's, so no wall-clock time may be in it.
  std::ifstream ja(dir / "a/gains.json"), jb(dir / "b/gains.json");
  EXPECT_EQ(std::string((std::istreambuf_iterator<char>(ja)), {}), std::string((std::istreambuf_iterator<char>(jb)), {}));
}

TEST(Cli, PaperGainsAuditControllerCertifiedObserverNot) {
  const Outcome r = obsctl("verify " + kSpec + " --gains " OBSCTL_SOURCE_DIR "/specs/paper_gains.json");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("controller certified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("observer NOT certified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("b=-2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("39."), std::string::npos) << r.output;
  // The loop the firmware would run with them: not certified at 1 kHz, nor at any rate.
  EXPECT_NE(r.output.find("discrete (Euler, 1000 Hz): NOT certified; no certified rate up to"), std::string::npos) << r.output;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// The robot spec at another rate, float step (the fixed step's formats are sized for 1 kHz).
std::string robotAtRate(const fs::path& dir, long rate) {
  std::string text = readText(kSpec);
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    if (at == std::string::npos) return false;
    text.replace(at, from.size(), to);
    return true;
  };
  EXPECT_TRUE(replace("rate_hz = 1000", "rate_hz = " + std::to_string(rate)));
  EXPECT_TRUE(replace("arithmetic = \"fixed\"", "arithmetic = \"float\""));
  return write(dir, "robot_" + std::to_string(rate) + ".toml", text);
}

// The first number after key in text (gains.json's layout: "key": value).
double jsonNumber(const std::string& text, const std::string& key) {
  const auto at = text.find("\"" + key + "\": ");
  if (at == std::string::npos) return -1.0;
  return std::stod(text.substr(at + key.size() + 4));
}

TEST(Cli, SynthProvesTheSampledLoopAndTheBuildRuleRefusesARateJustBelowItsRange) {
  const fs::path dir = scratch("sampled");
  const Outcome r = obsctl("synth " + kSpec + " -o " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("continuous: CERTIFIED; discrete (Euler, 1000 Hz): certified; certified rates >= "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the header's constants (the same P): CERTIFIED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("header differs from the solve: K: 4 of 4 entries rounded to float"), std::string::npos) << r.output;
  const std::string json = readText(dir / "out/gains.json");
  EXPECT_NE(json.find("\"firmware_rate_certified\": true"), std::string::npos);
  // synth's range is where the P it found at 1 kHz stops (no search below it).
  const double ofOneP = jsonNumber(json, "lowest_hz");
  ASSERT_GT(ofOneP, 1.0);
  ASSERT_LT(ofOneP, 1000.0);
  EXPECT_NE(json.find("\"searched\": false"), std::string::npos);
  EXPECT_EQ(obsctl("rate-check " + (dir / "out/gains.json").string()).code, 0);

  // verify searches the lowest rate (bisection).
  const Outcome v = obsctl("verify " + kSpec + " --gains " + (dir / "out/gains.json").string());
  const std::string tag = "certified rates: every rate >= ";
  const auto at = v.output.find(tag);
  ASSERT_NE(at, std::string::npos) << v.output;
  const double lowest = std::stod(v.output.substr(at + tag.size()));
  ASSERT_GT(lowest, 1.0);
  ASSERT_LE(lowest, ofOneP);

  // One Hz below the searched end: synth still writes the continuous design (its solve at
  // that rate fails, so it searches the range), the build's rule refuses it and names the
  // range; at the end itself it passes.
  const auto low = static_cast<long>(lowest);
  for (const long rate : {low - 1, low}) {
    const std::string out = (dir / ("at" + std::to_string(rate))).string();
    const Outcome s = obsctl("synth " + robotAtRate(dir, rate) + " -o " + out);
    ASSERT_EQ(s.code, 0) << s.output;
    const Outcome c = obsctl("rate-check " + out + "/gains.json");
    if (rate < low) {
      EXPECT_EQ(c.code, 3) << c.output;
      EXPECT_NE(c.output.find("error: firmware.rate_hz = " + std::to_string(rate) +
                              " Hz is outside the range these gains are certified for: certified rates are every rate >= " +
                              std::to_string(low) + " Hz"),
                std::string::npos)
          << c.output;
    } else {
      EXPECT_EQ(c.code, 0) << c.output;
    }
  }
}

TEST(Cli, DesignForTheRateIsCertifiedWhereTheContinuousDesignIsRefused) {
  // docs/sampled-data.md's example: the robot at 40 Hz.
  const fs::path dir = scratch("for_rate");
  const std::string slow = OBSCTL_SOURCE_DIR "/docs/examples/robot_40hz.toml";
  const Outcome s = obsctl("synth " + slow + " -o " + (dir / "slow").string());
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_NE(s.output.find("discrete (Euler, 40 Hz): certified"), std::string::npos) << s.output;
  EXPECT_EQ(obsctl("rate-check " + (dir / "slow/gains.json").string()).code, 0);
  // The continuous design's gains at the same 40 Hz: refused.
  ASSERT_EQ(obsctl("synth " + kSpec + " -o " + (dir / "continuous").string()).code, 0);
  const Outcome v = obsctl("verify " + slow + " --gains " + (dir / "continuous/gains.json").string());
  EXPECT_NE(v.output.find("discrete (Euler, 40 Hz): NOT certified"), std::string::npos) << v.output;
}

TEST(Cli, RateCheckWithoutASampledVerdictIsBadInput) {
  const fs::path dir = scratch("ratecheck");
  const Outcome r = obsctl("rate-check " + write(dir, "g.json", "{\"K\": [[1]]}"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sampled"), std::string::npos) << r.output;
}

TEST(Cli, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const fs::path dir = scratch("bad");
  const std::string spec = write(dir, "bad.toml", obsctl::test::robotWith("K_max = 100.0", "K_max = [1"));
  const Outcome r = obsctl("synth " + spec + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.toml:"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
  const std::string unbounded = write(dir, "unbounded.toml", obsctl::test::robotWith("gamma*sin(x3)", "x3*x3"));
  const Outcome u = obsctl("synth " + unbounded + " -o " + (dir / "out").string());
  EXPECT_EQ(u.code, 2) << u.output;
  EXPECT_NE(u.output.find("df4/dx3"), std::string::npos) << u.output;
  EXPECT_EQ(obsctl("synth /nonexistent.toml -o " + (dir / "out").string()).code, 2);
  EXPECT_EQ(obsctl("synth").code, 2) << "usage errors are bad input";
  const std::string gains = write(dir, "gains.json", "{\"K\": [[1, 2, 3]], \"L\": [[0,0],[0,0],[0,0],[0,0]]}");
  const Outcome g = obsctl("verify " + kSpec + " --gains " + gains);
  EXPECT_EQ(g.code, 2) << g.output;
  EXPECT_NE(g.output.find("gains.json: K[1]"), std::string::npos) << g.output;
}

TEST(Cli, InfeasibleDesignExitsThreeAndWritesNothing) {
  const fs::path dir = scratch("infeasible");
  const std::string spec = write(dir, "s.toml", obsctl::test::robotWith("[-10.0, 1.0, 0.0, 0.0]", "[1.0, 0.0, 0.0, 0.0]"));
  const Outcome r = obsctl("synth " + spec + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("step 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Every entry under dir, so a test can say nothing (no temporary either) was left.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  if (fs::exists(dir))
    for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.begin(), out.end());
  return out;
}

// gains.json and obsctl_gains.h land together or not at all: with gains.json impossible to
// write (a directory of that name), the header is not left behind either.
TEST(Cli, SynthWritesBothOutputsOrNeither) {
  const fs::path dir = scratch("pair");
  const std::string spec = write(dir, "s.toml", obsctl::test::robotSpecText());
  fs::create_directories(dir / "out/gains.json/inside");
  const Outcome r = obsctl("synth " + spec + " -o " + (dir / "out").string());
  EXPECT_EQ(r.code, 1) << r.output;  // a file that cannot be written (README, exit codes)
  EXPECT_NE(r.output.find("gains.json"), std::string::npos) << r.output;
  EXPECT_EQ(entries(dir / "out"), (std::vector<std::string>{"gains.json", "gains.json/inside"})) << r.output;
}

// The spec's name reaches the header as a C string and inside comments: whatever it holds,
// the header compiles (ISO C, trigraphs on) and OBSCTL_SPEC_NAME is the name itself.
TEST(Cli, SpecNameIsEscapedIntoTheHeader) {
  const fs::path dir = scratch("name");
  const std::string name = "a */ #error injected /* \" \\ ?\?/ \\\" end";
  const std::string spec =
      write(dir, "s.toml", obsctl::test::robotWith("name = \"robot\"", "name = '" + name + "'"));
  const Outcome r = obsctl("synth " + spec + " -o " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  write(dir, "name.c", "#include <stdio.h>\n#include \"obsctl_gains.h\"\nint main(void) { fputs(OBSCTL_SPEC_NAME, stdout); return 0; }\n");
  const Outcome cc = obsctl::test::runCommand("cc -std=c11 -trigraphs -I" + (dir / "out").string() + " -I" OBSCTL_SOURCE_DIR "/common -o " +
                                              (dir / "name").string() + " " + (dir / "name.c").string() + " 2>&1");
  ASSERT_EQ(cc.code, 0) << cc.output;
  const Outcome run = obsctl::test::runCommand((dir / "name").string());
  EXPECT_EQ(run.output, name);
}

// A user Jacobian bound that sampling cannot refute is an assumption of the certificate:
// it travels with the gains (gains.json, the header's banner) and verify repeats it.
TEST(Cli, UnrefutedUserBoundTravelsWithTheGains) {
  const fs::path dir = scratch("caveat");
  // d/dx3 of gamma sin(x3) cos(x3)^2 lies in [-gamma, gamma]; interval arithmetic encloses
  // it in [-3 gamma, 3 gamma], so the user's [-5, 5] is narrower than what obsctl proves.
  std::string text = obsctl::test::robotWith(
      "g = [\"x1\", \"sin(2*x2)\"]",
      "g = [\"x1\", \"sin(2*x2)\"]\njacobian_bounds = [{ function = \"f\", row = 4, col = 3, lo = -5, hi = 5 }]");
  text.replace(text.find("gamma*sin(x3)"), 13, "gamma*sin(x3)*cos(x3)^2");
  const std::string spec = write(dir, "s.toml", text);
  const Outcome r = obsctl("synth " + spec + " -o " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string json = readText(dir / "out/gains.json");
  EXPECT_NE(json.find("\"caveats\": [\n    \"plant.jacobian_bounds[1]: df4/dx3 bound [-5, 5] is narrower than the proven enclosure"),
            std::string::npos)
      << json;
  EXPECT_NE(readText(dir / "out/obsctl_gains.h").find(" * CAVEAT: plant.jacobian_bounds[1]: df4/dx3 bound [-5, 5]"),
            std::string::npos);
  const Outcome v = obsctl("verify " + spec + " --gains " + (dir / "out/gains.json").string());
  EXPECT_EQ(v.code, 0) << v.output;
  EXPECT_NE(v.output.find("CAVEAT: plant.jacobian_bounds[1]"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("closed loop certified, assuming 1 user Jacobian bound(s) not proven"), std::string::npos) << v.output;
  // Without the user's bound there is no caveat.
  const Outcome plain = obsctl("synth " + write(dir, "plain.toml", obsctl::test::robotSpecText()) + " -o " + (dir / "plain").string());
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_NE(readText(dir / "plain/gains.json").find("\"caveats\": []"), std::string::npos);
}

// K_max and L_max hold for the gains themselves, not only inside the solver's tolerance.
TEST(Cli, GainBoundsAreCheckedAfterTheSolveAndInVerify) {
  const fs::path dir = scratch("bounds");
  const Outcome tiny = obsctl("synth " + write(dir, "tiny.toml", obsctl::test::robotWith("K_max = 100.0", "K_max = 1e-20")) +
                              " -o " + (dir / "tiny").string());
  EXPECT_EQ(tiny.code, 3) << tiny.output;
  EXPECT_FALSE(fs::exists(dir / "tiny"));
  const Outcome good = obsctl("synth " + write(dir, "s.toml", obsctl::test::robotSpecText()) + " -o " + (dir / "out").string());
  ASSERT_EQ(good.code, 0) << good.output;
  const std::string low = write(dir, "low.toml", obsctl::test::robotWith("K_max = 100.0", "K_max = 0.5"));  // its K has norm 0.97
  const Outcome v = obsctl("verify " + low + " --gains " + (dir / "out/gains.json").string());
  EXPECT_EQ(v.code, 3) << v.output;
  EXPECT_NE(v.output.find("exceeds design.K_max = 0.5"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("gains over the spec's bounds"), std::string::npos) << v.output;
}

}  // namespace
