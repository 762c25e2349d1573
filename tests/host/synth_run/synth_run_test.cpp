// synth_run::synthesize as its callers see it: a refusal stops the run with its reason and
// writes nothing, the stages' text goes to the stream given, and --set edits are what the
// stages run on. (tests/host/cli covers the command's messages and exit codes.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../run_command.hpp"
#include "../test_specs.hpp"
#include "synth_run/synth_run.hpp"

namespace {

namespace fs = std::filesystem;
using obsctl::synth_run::SynthRequest;
using obsctl::synth_run::SynthResult;
using obsctl::synth_run::SynthStatus;

// The spec text as DIR/s.toml; returns its path.
std::string specIn(const fs::path& dir, const std::string& text) {
  std::ofstream(dir / "s.toml") << text;
  return (dir / "s.toml").string();
}

TEST(SynthRun, AnInfeasibleSpecStopsAtStepOneAndWritesNothing) {
  const fs::path dir = obsctl::test::scratchDir("synth_run_test", "infeasible");
  const std::string spec = specIn(dir, obsctl::test::robotWith("[-10.0, 1.0, 0.0, 0.0]", "[1.0, 0.0, 0.0, 0.0]"));
  std::ostringstream out;
  const SynthResult r = obsctl::synth_run::synthesize(SynthRequest{spec, (dir / "out").string(), {}, false}, out);
  EXPECT_EQ(r.status, SynthStatus::notCertified);
  EXPECT_EQ(r.refusal.rfind(spec + ": step 1 (controller) found no gains: ", 0), 0u) << r.refusal;
  EXPECT_NE(out.str().find("spec " + spec + " (robot,"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("step 1 (controller K): infeasible"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("step 2"), std::string::npos) << "no step 2 after step 1 failed: " << out.str();
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// The edit is what the stages run on: the robot, certified as it is, is refused for its
// edited gain bound, and the refusal names the edited spec.
TEST(SynthRun, TheEditedSpecIsWhatTheStagesCheck) {
  const fs::path dir = obsctl::test::scratchDir("synth_run_test", "edited");
  const std::string spec = specIn(dir, obsctl::test::robotSpecText());
  std::ostringstream out;
  const SynthResult r = obsctl::synth_run::synthesize(
      SynthRequest{spec, (dir / "out").string(), {obsctl::parseSpecEdit("design.K_max=1e-20")}, false}, out);
  EXPECT_EQ(r.status, SynthStatus::notCertified);
  EXPECT_EQ(r.refusal.rfind(spec + " with --set: ||K||_2 = ", 0), 0u) << r.refusal;
  EXPECT_NE(r.refusal.find("exceeds design.K_max = 1e-20"), std::string::npos) << r.refusal;
  EXPECT_NE(out.str().find("continuous certificate:"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("wrote "), std::string::npos) << out.str();
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
