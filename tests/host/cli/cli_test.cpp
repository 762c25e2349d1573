// The obsctl executable end to end: exit codes, messages, and files left behind.
#include <gtest/gtest.h>

#include "../run_command.hpp"
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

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
}

TEST(Cli, PaperGainsAuditControllerCertifiedObserverNot) {
  const Outcome r = obsctl("verify " + kSpec + " --gains " OBSCTL_SOURCE_DIR "/specs/paper_gains.json");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("controller certified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("observer NOT certified"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("b=-2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("39."), std::string::npos) << r.output;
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

}  // namespace
