// obsctl campaign: draws, shards, records, the campaign file's errors, split against unsplit
// merges, replay, the host plant against obsctl simulate, and [plant.true].
#include <gtest/gtest.h>

#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "../run_command.hpp"
#include "campaign/campaign_file.hpp"
#include "campaign/certificate.hpp"
#include "campaign/draw.hpp"
#include "campaign/shard.hpp"
#include "io/firmware_file.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"

namespace {

namespace fs = std::filesystem;
using obsctl::test::obsctl;
using obsctl::test::Outcome;

const std::string kRobot = OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void put(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

class Campaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = obsctl::test::scratchDir("campaign_test", "suite");
    const Outcome r = obsctl("synth " + kRobot + " -o " + (dir_ / "gains").string());
    ASSERT_EQ(r.code, 0) << r.output;
    gains_ = (dir_ / "gains" / "gains.json").string();
  }
  // A campaign file in its own folder: spec and gains named absolutely, then body.
  static fs::path campaign(const std::string& name, const std::string& body) {
    const fs::path d = dir_ / name;
    fs::create_directories(d);
    put(d / "c.toml", "spec = \"" + kRobot + "\"\ngains = \"" + gains_ + "\"\n" + body);
    return d / "c.toml";
  }
  static inline fs::path dir_;
  static inline std::string gains_;
};

const std::string kMixed = R"(runs = 12
seed = 5
seconds = 2
backend = "float"
[x0]
box = [[-1, 1], [-1, 1], [-1, 1], [-1, 1]]
[[mismatch]]
name = "stiffness"
entries = ["A[2,1]", "A[2,3]", "A[4,3]"]
uniform = [-0.3, 0.3]
[[mismatch]]
parameter = "gamma"
normal = [0.0, 0.1]
[noise]
scenarios = ["clean", "sine240", "sweep"]
amplitude = { uniform = [0.5, 1.5] }
)";

TEST_F(Campaign, DrawsDependOnSeedAndIndexAloneAndStayInTheirBoxes) {
  const obsctl::campaign::Campaign c = obsctl::campaign::loadCampaign(campaign("draws", kMixed).string());
  const obsctl::Spec spec = obsctl::loadSpec(kRobot);
  std::set<std::string> scenarios;
  for (long i = 0; i < 200; ++i) {
    const auto a = obsctl::campaign::drawRun(c, spec, i);
    const auto b = obsctl::campaign::drawRun(c, spec, i);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.x0, b.x0);
    EXPECT_EQ(a.mismatch, b.mismatch);
    EXPECT_EQ(a.amplitude, b.amplitude);
    for (int k = 0; k < 4; ++k) {
      EXPECT_GE(a.x0(k), -1.0);
      EXPECT_LT(a.x0(k), 1.0);
    }
    EXPECT_EQ(a.xhat0, spec.design.xhat0);  // not drawn: the design's
    EXPECT_GE(a.mismatch[0], -0.3);
    EXPECT_LT(a.mismatch[0], 0.3);
    scenarios.insert(a.scenario);
    if (a.scenario == "clean") {
      EXPECT_EQ(a.amplitude, 0.0);
    }
    if (a.scenario == "sweep") {
      EXPECT_GE(a.amplitude, 0.45 * 0.5);
      EXPECT_LE(a.amplitude, 0.45 * 1.5);
    }
    EXPECT_NE(obsctl::campaign::drawRun(c, spec, i + 1).x0, a.x0);
  }
  EXPECT_EQ(scenarios, (std::set<std::string>{"clean", "sine240", "sweep"}));
  EXPECT_NE(obsctl::campaign::runSeed(5, 3), obsctl::campaign::runSeed(6, 3));
}

// levels: every drawn mismatch is one of the K values over the range, each of them drawn.
TEST_F(Campaign, LevelsMoveDrawsToTheirGrid) {
  std::string body = kMixed;
  body.insert(body.find("uniform = [-0.3, 0.3]\n") + std::string("uniform = [-0.3, 0.3]\n").size(), "levels = 3\n");
  body.insert(body.find("normal = [0.0, 0.1]\n") + std::string("normal = [0.0, 0.1]\n").size(), "levels = 2\n");
  const obsctl::campaign::Campaign c = obsctl::campaign::loadCampaign(campaign("levels", body).string());
  const obsctl::campaign::Campaign plain = obsctl::campaign::loadCampaign(campaign("nolevels", kMixed).string());
  const obsctl::Spec spec = obsctl::loadSpec(kRobot);
  std::set<double> stiffness, gamma;
  for (long i = 0; i < 100; ++i) {
    const auto a = obsctl::campaign::drawRun(c, spec, i);
    const auto b = obsctl::campaign::drawRun(plain, spec, i);
    stiffness.insert(a.mismatch[0]);
    gamma.insert(a.mismatch[1]);
    EXPECT_EQ(a.x0, b.x0);  // the same draws, moved: the stream is unchanged
    EXPECT_LE(std::fabs(a.mismatch[0] - b.mismatch[0]), 0.15 + 1e-12);
  }
  const auto near = [](const std::set<double>& got, const std::vector<double>& want) {
    if (got.size() != want.size()) return false;
    std::size_t k = 0;
    for (double v : got)
      if (std::fabs(v - want[k++]) > 1e-12) return false;
    return true;
  };
  EXPECT_TRUE(near(stiffness, {-0.3, 0.0, 0.3}));
  EXPECT_TRUE(near(gamma, {-0.3, 0.3}));  // mean +- 3 sd
}

// The certificate's sections of gains.json: a box spec's proven region and the largest
// certified amplitudes; a spec without a box is certified from every start.
TEST_F(Campaign, CertificateSectionsSetRunsBesideTheProof) {
  obsctl::Spec spec = obsctl::loadSpec(kRobot);
  const fs::path g = dir_ / "certificate.json";
  std::string P = "[";
  for (int r = 0; r < 8; ++r) {
    P += r ? ", [" : "[";
    for (int c = 0; c < 8; ++c) P += std::string(c ? ", " : "") + (r == c ? "2.0" : "0.0");
    P += "]";
  }
  P += "]";
  put(g, R"({"sampled": {"firmware_rate_certified": true},
             "proven_region": {"discrete": {"proven": true, "c": 1.0, "P": )" + P + R"(}},
             "noise": {"largest_amplitude": {"y": {"discrete": {"proven": 0.5, "refused": 0.51}},
                                             "y_and_f": {"discrete": {"proven": 0.25, "refused": 0.26}}}}})");
  Eigen::VectorXd x0 = Eigen::VectorXd::Constant(4, 0.3), xhat0 = x0;  // V = 2 * 4 * 0.09 = 0.72
  const auto global = obsctl::campaign::readCertificate(g.string(), spec);
  EXPECT_TRUE(global.global);  // the robot has no box
  EXPECT_EQ(global.startInside(10.0 * x0, -x0), std::optional<bool>(true));
  spec.box = obsctl::StateBox{Eigen::VectorXd::Constant(4, -1.0), Eigen::VectorXd::Constant(4, 1.0)};
  const auto boxed = obsctl::campaign::readCertificate(g.string(), spec);
  EXPECT_FALSE(boxed.global);
  EXPECT_EQ(boxed.startInside(x0, xhat0), std::optional<bool>(true));
  EXPECT_EQ(boxed.startInside(x0, -x0), std::optional<bool>(false));  // V = 0.72 + 2 * 4 * 0.36
  EXPECT_EQ(boxed.amplitudeCertified(0.45, false), std::optional<bool>(true));
  EXPECT_EQ(boxed.amplitudeCertified(0.45, true), std::optional<bool>(false));
  EXPECT_EQ(boxed.amplitudeCertified(0.0, true), std::optional<bool>(true));
  put(g, R"({"sampled": {"firmware_rate_certified": false}})");
  const auto none = obsctl::campaign::readCertificate(g.string(), spec);
  EXPECT_EQ(none.startInside(x0, xhat0), std::nullopt);
  EXPECT_EQ(none.amplitudeCertified(0.1, false), std::nullopt);
  put(g, R"({"sampled": {"firmware_rate_certified": true}, "proven_region": {"discrete": {"proven": true, "c": 1, "P": [[1]]}}})");
  EXPECT_THROW(obsctl::campaign::readCertificate(g.string(), spec), obsctl::InputError);
}

TEST(CampaignShard, BlocksCoverEveryRunOnce) {
  for (long total : {1L, 7L, 200L, 1001L})
    for (long count = 1; count <= std::min(total, 9L); ++count) {
      long next = 0;
      for (long i = 0; i < count; ++i) {
        const auto [b, e] = obsctl::campaign::shardRange(total, i, count);
        EXPECT_EQ(b, next);
        EXPECT_GE(e - b, total / count);
        EXPECT_LE(e - b, total / count + 1);
        next = e;
      }
      EXPECT_EQ(next, total);
    }
}

TEST(CampaignShard, IndexFromTheSchedulersEnvironment) {
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::setenv("JOB_COMPLETION_INDEX", "2", 1);
  auto s = obsctl::campaign::resolveShard(std::nullopt, 4, 200);
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.begin, 100);
  EXPECT_EQ(s.end, 150);
  ::setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  EXPECT_EQ(obsctl::campaign::resolveShard(std::nullopt, 4, 200).index, 3);  // Slurm's first
  EXPECT_EQ(obsctl::campaign::resolveShard(1L, 4, 200).index, 1);            // --index over both
  EXPECT_THROW(obsctl::campaign::resolveShard(std::nullopt, 3, 200), obsctl::InputError);  // 3 of 3
  ::setenv("SLURM_ARRAY_TASK_ID", "x", 1);
  EXPECT_THROW(obsctl::campaign::resolveShard(std::nullopt, 4, 200), obsctl::InputError);
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  ::unsetenv("JOB_COMPLETION_INDEX");
  EXPECT_THROW(obsctl::campaign::resolveShard(std::nullopt, 5, 4), obsctl::InputError);  // more shards than runs
}

TEST_F(Campaign, BadCampaignFilesAreOneLineAndExitTwo) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"runs = 0\nseed = 1\n", "runs: must be an integer in 1.."},
      {"runs = 5\n", "seed: missing"},
      {"runs = 5\nseed = 1\ncolour = 3\n", "colour: unknown key"},
      {"runs = 5\nseed = 1\nbackend = \"simd\"\n", "backend: 'simd' is not one of"},
      {"runs = 5\nseed = 1\n[x0]\nbox = [[-1, 1]]\n", "x0.box: has 1 entries, the spec has 4 states"},
      {"runs = 5\nseed = 1\n[x0]\nbox = [[1, -1], [0, 0], [0, 0], [0, 0]]\n", "x0.box[1]: lo must not exceed hi"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nparameter = \"beta\"\nuniform = [0, 1]\n", "mismatch[1].parameter: 'beta' is not in"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nname = \"k\"\nentries = [\"A[1,3]\"]\nuniform = [0, 1]\n", "mismatch[1].entries[1]: is zero"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nname = \"k\"\nentries = [\"B[1,1]\"]\nuniform = [0, 1]\n", "must be \"A[row,col]\""},
      {"runs = 5\nseed = 1\n[[mismatch]]\nparameter = \"gamma\"\nuniform = [-1.5, 0]\n", "must stay above -1"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nparameter = \"gamma\"\n", "needs one of uniform"},
      {"runs = 5\nseed = 1\n[noise]\nscenarios = [\"loud\"]\n", "noise.scenarios[1]: unknown scenario 'loud'"},
      {"runs = 5\nseed = 1\nbackend = \"fixed\"\n[noise]\nscenarios = [\"sweep\"]\namplitude = { uniform = [1, 2] }\n",
       "noise.amplitude: the fixed backend's formats hold amplitudes up to"},
      {"runs = 5\nseed = 1\n[convergence]\nband = 2\n", "convergence.band: must be in (0, 1)"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nparameter = \"gamma\"\nuniform = [0, 1]\nlevels = 1\n", "mismatch[1].levels: must be 0 (none) or at least 2"},
      {"runs = 5\nseed = 1\ndecimation = 4\n", "decimation: only the simavr backend streams samples"},
      {"runs = 5\nseed = 1\nbackend = \"simavr\"\ndecimation = 0\n", "decimation: must be an integer in 1..1000"},
      {"runs = 5\nseed = 1\nbackend = \"simavr\"\n[noise]\nscenarios = [\"sweep\"]\namplitude = { uniform = [1, 2] }\n",
       "noise.amplitude: the fixed backend's formats hold amplitudes up to"},
      {"runs = [5\n", "malformed TOML"},
      {"runs = 5\nseed = 1\nseconds = 1e-9\n", "seconds: 1e-09 s holds no loop step at the spec's rate 1000 Hz"},
      {"runs = 5\nseed = 1\n[x0]\nbox = [[-1e12, 1], [0, 0], [0, 0], [0, 0]]\n", "x0.box[1][1]: magnitude -1e+12 is above the limit"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nname = \"k\"\nentries = [\"A[99999999999,1]\"]\nuniform = [0, 1]\n", "A is 4x4"},
      {"runs = 5\nseed = 1\n[[mismatch]]\nname = \"k\"\nentries = [\"A[2,1]\", \"A[2,1]\"]\nuniform = [0, 1]\n", "A[2,1] is listed twice"},
  };
  int k = 0;
  for (const auto& [body, message] : cases) {
    const fs::path c = campaign("bad" + std::to_string(k++), body);
    const Outcome r = obsctl("campaign " + c.string() + " -o " + (c.parent_path() / "out").string());
    EXPECT_EQ(r.code, 2) << body << r.output;
    EXPECT_NE(r.output.find(c.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << body << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(c.parent_path() / "out")) << body;
  }
  const fs::path noGains = dir_ / "nogains.toml";
  put(noGains, "spec = \"" + kRobot + "\"\nruns = 5\nseed = 1\n");
  const Outcome r = obsctl("campaign " + noGains.string() + " -o " + (dir_ / "nogains").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("gains: missing (or give --gains"), std::string::npos) << r.output;
  EXPECT_EQ(obsctl("campaign " + noGains.string() + " --gains " + gains_ + " --run 5").code, 2);  // runs 0..4
  EXPECT_EQ(obsctl("campaign " + noGains.string() + " --gains " + gains_ + " -o x --index 4 --count 4").code, 2);
  EXPECT_EQ(obsctl("campaign " + noGains.string() + " --gains " + gains_ + " --merge").code, 2);  // no -o
}

TEST_F(Campaign, SplitRunsMergeToTheUnsplitSummaryAndResumeSkipsRecords) {
  const fs::path c = campaign("split", kMixed);
  const std::string one = (c.parent_path() / "one").string(), three = (c.parent_path() / "three").string();
  Outcome r = obsctl("campaign " + c.string() + " -o " + one);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("12 run, 0 skipped"), std::string::npos) << r.output;
  for (int i = 2; i >= 0; --i) {  // any order
    r = obsctl("campaign " + c.string() + " -o " + three + " --index " + std::to_string(i) + " --count 3");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("4 run, 0 skipped"), std::string::npos) << r.output;
  }
  // A record removed, the rest kept: the rerun runs that one only.
  fs::remove(fs::path(three) / "runs" / "run-00000005.csv");
  r = obsctl("campaign " + c.string() + " -o " + three + " --index 1 --count 3");
  EXPECT_NE(r.output.find("1 run, 3 skipped"), std::string::npos) << r.output;
  for (const std::string& d : {one, three}) {
    r = obsctl("campaign " + c.string() + " --merge -o " + d);
    ASSERT_EQ(r.code, 0) << r.output;
  }
  for (const char* f : {"summary.md", "results.csv", "convergence_stiffness.csv", "convergence_mismatch.png", "convergence_start.png"})
    EXPECT_EQ(slurp(fs::path(one) / f), slurp(fs::path(three) / f)) << f;
  const std::string summary = slurp(fs::path(one) / "summary.md");
  EXPECT_NE(summary.find("obsctl campaign " + c.string() + " --run "), std::string::npos) << summary;
  EXPECT_NE(summary.find("| sweep |"), std::string::npos);

  // Replay: the record's row again, alone, and the run's every step.
  const std::string record = slurp(fs::path(one) / "runs" / "run-00000007.csv");
  r = obsctl("campaign " + c.string() + " --run 7 --csv " + (c.parent_path() / "run7.csv").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output.substr(0, record.size()), record);
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(*std::make_unique<std::ifstream>(c.parent_path() / "run7.csv")), {}, '\n'), 2001);

  // A record of another campaign (other gains) is refused, not mixed in.
  put(c, slurp(c) + "# changed\n");
  r = obsctl("campaign " + c.string() + " --merge -o " + one);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("another version of the campaign file"), std::string::npos) << r.output;
}

// Runs too short to reach the band: the merge still draws its plots (gnuplot refuses a
// curve whose values are all undefined, so the time-to-band curves are left out).
TEST_F(Campaign, MergeOfRunsThatNeverReachTheBandStillPlots) {
  const fs::path c = campaign("never", "runs = 3\nseed = 1\nseconds = 0.002\n[x0]\nbox = [[-1, 1], [-1, 1], [-1, 1], [-1, 1]]\n"
                                       "[[mismatch]]\nparameter = \"gamma\"\nuniform = [-0.1, 0.1]\n");
  const std::string out = (c.parent_path() / "out").string();
  ASSERT_EQ(obsctl("campaign " + c.string() + " -o " + out).code, 0);
  const Outcome r = obsctl("campaign " + c.string() + " --merge -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("0 converged"), std::string::npos) << r.output;
  for (const char* f : {"convergence_mismatch.png", "convergence_start.png"}) EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  EXPECT_EQ(slurp(fs::path(out) / "convergence_mismatch.gp").find("axes x1y2"), std::string::npos);
}

TEST_F(Campaign, MergeRefusesMissingRecords) {
  const fs::path c = campaign("missing", "runs = 6\nseed = 1\nseconds = 1\n");
  const std::string out = (c.parent_path() / "out").string();
  ASSERT_EQ(obsctl("campaign " + c.string() + " -o " + out + " --index 0 --count 2").code, 0);
  const Outcome r = obsctl("campaign " + c.string() + " --merge -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("3 of 6 runs have no record (the first is run 3)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(fs::path(out) / "summary.md"));
}

// With the design's start and no mismatch, a campaign run is obsctl simulate's run: the same
// observer and controller step, the plant in double instead of the header's float products.
TEST_F(Campaign, NominalRunIsTheReferenceWithinThePlantsRounding) {
  for (const auto& [backend, tol] : std::vector<std::pair<std::string, std::string>>{
           {"double", "1e-5"}, {"float", "1e-5"}, {"fixed", "5e-4"}}) {
    const fs::path c = campaign("nominal-" + backend, "runs = 1\nseed = 1\nseconds = 5\nbackend = \"" + backend +
                                                          "\"\n[noise]\nscenarios = [\"sine240\"]\n");
    const fs::path d = c.parent_path();
    ASSERT_EQ(obsctl("campaign " + c.string() + " --run 0 --csv " + (d / "campaign.csv").string()).code, 0);
    ASSERT_EQ(obsctl("simulate " + kRobot + " --gains " + gains_ + " --precision " + backend +
                     " --scenario sine240 --seconds 5 --decimation 1 --csv " + (d / "simulate.csv").string()).code, 0);
    const Outcome r = obsctl("compare " + (d / "simulate.csv").string() + " " + (d / "campaign.csv").string() + " --tol " + tol);
    EXPECT_EQ(r.code, 0) << backend << "\n" << r.output;
    // And it is not the same run when the plant is off by 20 %.
    const fs::path off = campaign("off-" + backend, "runs = 1\nseed = 1\nseconds = 5\nbackend = \"" + backend +
                                                        "\"\n[noise]\nscenarios = [\"sine240\"]\n[[mismatch]]\nparameter = \"gamma\"\nuniform = [0.2, 0.2]\n");
    ASSERT_EQ(obsctl("campaign " + off.string() + " --run 0 --csv " + (off.parent_path() / "campaign.csv").string()).code, 0);
    EXPECT_EQ(obsctl("compare " + (d / "simulate.csv").string() + " " + (off.parent_path() / "campaign.csv").string() + " --tol " + tol).code, 1);
  }
}

// [plant.true]: simulate integrates the plant's own model, the observer keeps the design's;
// the same mismatch drawn by a campaign gives the same run within the plant's rounding.
TEST_F(Campaign, TruePlantInTheSpecIsTheCampaignsMismatch) {
  const fs::path d = dir_ / "true-plant";
  fs::create_directories(d);
  std::string text = slurp(kRobot);
  const std::string anchor = "[design]";
  text.insert(text.find(anchor), "[plant.true]\nparameters = { gamma = 4.329 }\n\n");
  put(d / "robot_true.toml", text);
  Outcome r = obsctl("simulate " + (d / "robot_true.toml").string() + " --gains " + gains_ +
                     " --scenario sine240 --seconds 5 --decimation 1 --csv " + (d / "simulate.csv").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const fs::path c = campaign("true-plant-campaign", "runs = 1\nseed = 1\nseconds = 5\n[noise]\nscenarios = [\"sine240\"]\n"
                                                     "[[mismatch]]\nparameter = \"gamma\"\nuniform = [0.3, 0.3]\n");
  ASSERT_EQ(obsctl("campaign " + c.string() + " --run 0 --csv " + (d / "campaign.csv").string()).code, 0);
  r = obsctl("compare " + (d / "simulate.csv").string() + " " + (d / "campaign.csv").string() + " --tol 1e-5");
  EXPECT_EQ(r.code, 0) << r.output;
  // The nominal spec's run is another one.
  ASSERT_EQ(obsctl("simulate " + kRobot + " --gains " + gains_ + " --scenario sine240 --seconds 5 --decimation 1 --csv " +
                   (d / "nominal.csv").string()).code, 0);
  EXPECT_EQ(obsctl("compare " + (d / "nominal.csv").string() + " " + (d / "simulate.csv").string() + " --tol 1e-5").code, 1);

  // The header carries both models; the design's parts are the nominal header's.
  ASSERT_EQ(obsctl("synth " + (d / "robot_true.toml").string() + " -o " + (d / "synth").string()).code, 0);
  const std::string header = slurp(d / "synth" / "obsctl_gains.h");
  EXPECT_NE(header.find("#define OBSCTL_PLANT_TRUE 1"), std::string::npos);
  EXPECT_NE(header.find("/* plant parameter gamma = 4.329f (design 3.32999992f) */"), std::string::npos) << header;
  // firmware.json says the same for the tools.
  const obsctl::io::FirmwareFile firmware = obsctl::io::readFirmwareFile((d / "synth" / "firmware.json").string());
  ASSERT_TRUE(firmware.truePlant);
  EXPECT_EQ(firmware.truePlant->parameters.at("gamma"), 4.329);
  const std::string nominal = slurp(fs::path(gains_).parent_path() / "obsctl_gains.h");
  const auto section = [](const std::string& h, const std::string& from, const std::string& to) {
    const std::size_t a = h.find(from);
    return h.substr(a, h.find(to, a) - a);
  };
  EXPECT_EQ(section(header, "static inline void obsctl_fx_hot_euler_observer", "}"),
            section(nominal, "static inline void obsctl_fx_hot_euler_observer", "}"));
  EXPECT_NE(section(header, "static inline void obsctl_fx_hot_euler_plant", "}"),
            section(nominal, "static inline void obsctl_fx_hot_euler_plant", "}"));
}

// The largest |error| of signal relative to its peak, from obsctl compare's table.
double relativeError(const std::string& compareOutput, const std::string& signal) {
  std::istringstream in(compareOutput);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string name;
    double absError = 0, step = 0, peak = 0, rel = -1;
    if (row >> name >> absError >> step >> peak >> rel && name == signal) return rel;
  }
  return -1.0;
}

// simulate --continuous: the plant's half integrates [plant.true] too. Its plant states
// stay within the Euler step's error of the discrete run of the same spec, and far from
// the nominal spec's continuous run.
TEST_F(Campaign, ContinuousReferenceIntegratesTheTruePlant) {
  const fs::path d = dir_ / "true-continuous";
  fs::create_directories(d);
  std::string text = slurp(kRobot);
  text.insert(text.find("[design]"), "[plant.true]\nparameters = { gamma = 4.329 }\nA = [[-10.0, 1.0, 0.0, 0.0], [-34.02, -1.26, 34.02, 0.0], "
                                     "[0.0, 0.0, -22.0, 1.0], [1.95, 0.0, -13.65, -6.0]]\n\n");
  put(d / "true.toml", text);
  const std::string common = " --gains " + gains_ + " --scenario sine240 --seconds 5 --csv ";
  ASSERT_EQ(obsctl("simulate " + (d / "true.toml").string() + " --continuous" + common + (d / "cont.csv").string()).code, 0);
  ASSERT_EQ(obsctl("simulate " + (d / "true.toml").string() + common + (d / "disc.csv").string()).code, 0);
  ASSERT_EQ(obsctl("simulate " + kRobot + " --continuous" + common + (d / "nominal.csv").string()).code, 0);
  const Outcome same = obsctl("compare " + (d / "disc.csv").string() + " " + (d / "cont.csv").string());
  const Outcome other = obsctl("compare " + (d / "nominal.csv").string() + " " + (d / "cont.csv").string());
  for (const char* x : {"x1", "x2", "x3", "x4"}) {
    EXPECT_GE(relativeError(same.output, x), 0.0) << same.output;
    EXPECT_LT(relativeError(same.output, x), 0.01) << x << "\n" << same.output;
  }
  EXPECT_GT(relativeError(other.output, "x2"), 0.2) << other.output;
}

TEST_F(Campaign, BadTruePlantIsBadInput) {
  const std::string text = slurp(kRobot);
  const auto with = [&](const std::string& name, const std::string& block, const std::string& extra = "") {
    std::string t = text;
    t.insert(t.find("[design]"), block + "\n");
    if (!extra.empty()) t.replace(t.find("integrator = \"euler\""), 20, extra);
    put(dir_ / name, t);
    return obsctl("simulate " + (dir_ / name).string() + " --gains " + gains_ + " --csv " + (dir_ / (name + ".csv")).string());
  };
  Outcome r = with("tp1.toml", "[plant.true]\nparameters = { beta = 1.0 }");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("plant.true.parameters.beta: no such parameter"), std::string::npos) << r.output;
  r = with("tp2.toml", "[plant.true]\nA = [[1.0]]");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("plant.true.A: has 1 rows, expected 4"), std::string::npos) << r.output;
  r = with("tp3.toml", "[plant.true]\nB = [[1.0]]");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("plant.true.B: unknown key"), std::string::npos) << r.output;
}

// docs/campaigns.md shows the Slurm script and the GNU parallel line the engine tests run.
TEST(CampaignDocs, ShowTheScriptAndTheLineTheTestsRun) {
  const std::string docs = slurp(OBSCTL_SOURCE_DIR "/docs/campaigns.md");
  EXPECT_NE(docs.find(slurp(OBSCTL_SOURCE_DIR "/scripts/campaign.sbatch")), std::string::npos)
      << "docs/campaigns.md must quote scripts/campaign.sbatch as it is";
  const std::string test = slurp(OBSCTL_SOURCE_DIR "/tests/host/campaign/parallel_test.sh");
  for (const std::string& part : {std::string("parallel -j2 --joblog"), std::string("--resume-failed"),
                                  std::string("--index {} --count"), std::string("::: 0 1 2 3")}) {
    EXPECT_NE(docs.find(part), std::string::npos) << part;
    EXPECT_NE(test.find(part), std::string::npos) << part;
  }
}

}  // namespace
