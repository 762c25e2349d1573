// Hardware in the loop end to end, as a user runs it: obsctl hil against firmware/hil
// (built at OBSCTL_FIRMWARE_HIL_RATE by the obsctl_firmware_hil target) in simavr in this
// process and through obsctl simavr --pty, each trajectory against obsctl simulate --hil.
// Nothing here depends on wall-clock time: in-process runs are deterministic (simulated
// time), and the pty run is compared with the reference replaying the ys the chip
// reported it held, so a missed deadline under a loaded machine changes what is compared,
// not whether it matches.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "../host/child_process.hpp"
#include "../host/run_command.hpp"
#include "trajectory/trajectory.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kElf = OBSCTL_FIRMWARE_HIL_ELF;
const std::string kSpec = OBSCTL_FIRMWARE_HIL_SPEC;
const std::string kGains = (fs::path(OBSCTL_FIRMWARE_HIL_ELF).parent_path() / "gen" / "gains.json").string();

using Result = obsctl::test::Outcome;

Result obsctlRun(const std::string& args) { return obsctl::test::obsctlExe(args); }

fs::path tempDir(const std::string& name) { return obsctl::test::scratchDir("obsctl_hil_test", name); }

// obsctl compare at 1e-4 of each peak; also that both have every step.
void expectMatch(const std::string& reference, const std::string& run, std::size_t steps) {
  const auto a = obsctl::trajectory::readCsv(reference);
  const auto b = obsctl::trajectory::readCsv(run);
  ASSERT_EQ(a.samples.size(), steps);
  ASSERT_EQ(b.samples.size(), steps);
  const Result c = obsctlRun("compare " + reference + " " + run + " --tol 1e-4");
  EXPECT_EQ(c.code, 0) << c.output;
  EXPECT_NE(c.output.find("within tolerance"), std::string::npos) << c.output;
}

long count(const std::string& out, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(pattern))) return -1;
  return std::stol(m[1]);
}

TEST(Hil, InProcessSimavrMatchesSimulateHilWithNoMissedStep) {
  ASSERT_TRUE(fs::exists(kElf)) << kElf;
  const fs::path dir = tempDir("inproc");
  const std::string csv = (dir / "hil.csv").string(), timing = (dir / "timing.csv").string();
  const Result r = obsctlRun("hil " + kSpec + " --gains " + kGains + " --simavr " + kElf +
                             " --seconds 2 --scenario sine240 --csv " + csv + " --timing-csv " + timing);
  // Deterministic: simulated time, the host answering at once; no step may be missed.
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(count(r.output, R"(missed deadlines: chip (\d+))"), 0) << r.output;
  EXPECT_EQ(count(r.output, R"(, host (\d+) )"), 0) << r.output;
  const std::string ref = (dir / "ref.csv").string();
  const Result s = obsctlRun("simulate " + kSpec + " --gains " + kGains +
                             " --hil --seconds 2 --scenario sine240 --decimation 1 --csv " + ref);
  ASSERT_EQ(s.code, 0) << s.output;
  expectMatch(ref, csv, 2 * OBSCTL_FIRMWARE_HIL_RATE);
  // The plain discrete reference (y_k = g(x_k, u_k), one library) is a different
  // algorithm only in its arithmetic: float there, double plant here. It must be close,
  // and not identical, or the comparison above would not show that --hil is what runs.
  const std::string plain = (dir / "plain.csv").string();
  ASSERT_EQ(obsctlRun("simulate " + kSpec + " --gains " + kGains + " --precision float --seconds 2 "
                      "--scenario sine240 --decimation 1 --csv " + plain).code, 0);
  const Result c = obsctlRun("compare " + plain + " " + csv + " --tol 1e-12");
  EXPECT_EQ(c.code, 1) << c.output;
  // Every step has its timing row; the chip's round trip is in every fresh one.
  std::ifstream in(timing);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "step,fresh,lost,y_step,round_trip_us,host_turnaround_us,u_after_y_us,chip_cycles,chip_missed,host_late");
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(line.rfind(std::to_string(rows - 1) + ",1,0," + std::to_string(rows - 1) + ",", 0), 0u) << line;
  }
  EXPECT_EQ(rows, 2 * OBSCTL_FIRMWARE_HIL_RATE);
}

TEST(Hil, ThroughThePtyMatchesSimulateHilReplayingItsHeldYs) {
  ASSERT_TRUE(fs::exists(kElf)) << kElf;
  obsctl::test::ChildProcess board({OBSCTL_EXE, "simavr", kElf, "--pty"});
  std::string port;
  if (auto line = board.readLine(20s); line && line->rfind("pty: ", 0) == 0) port = line->substr(5);
  ASSERT_FALSE(port.empty()) << board.output();
  const fs::path dir = tempDir("pty");
  const std::string csv = (dir / "hil.csv").string(), timing = (dir / "timing.csv").string();
  // --allow-missed: on a loaded machine the real-time bridge can let a y miss its tick;
  // those are counted (and printed here), and the replay below holds the same ys.
  const Result r = obsctlRun("hil " + kSpec + " --gains " + kGains + " --port " + port + " --seconds 3 --csv " + csv +
                             " --timing-csv " + timing + " --allow-missed");
  ASSERT_EQ(r.code, 0) << r.output;
  std::cout << r.output;
  EXPECT_EQ(count(r.output, R"(lost HIL_U (\d+))"), 0) << r.output;
  EXPECT_EQ(count(r.output, R"(corrupt frames (\d+) from the chip)"), 0) << r.output;
  const std::string ref = (dir / "ref.csv").string();
  const Result s = obsctlRun("simulate " + kSpec + " --gains " + kGains + " --hil --replay " + timing +
                             " --seconds 3 --decimation 1 --csv " + ref);
  ASSERT_EQ(s.code, 0) << s.output;
  expectMatch(ref, csv, 3 * OBSCTL_FIRMWARE_HIL_RATE);
}

TEST(Hil, RefusesAChipBuiltFromAnotherSpec) {
  ASSERT_TRUE(fs::exists(kElf)) << kElf;
  // The firmware's own spec at its 1 kHz: same plant, another hash.
  const Result r = obsctlRun("hil " OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml --gains " + kGains + " --simavr " +
                             kElf + " --seconds 1");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("the chip was built from spec"), std::string::npos) << r.output;
}

TEST(Hil, BadCommandLinesAreBadInput) {
  Result r = obsctlRun("hil " + kSpec + " --gains " + kGains + " --seconds 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--port"), std::string::npos) << r.output;
  r = obsctlRun("hil " + kSpec + " --gains " + kGains + " --simavr " + kElf + " --seconds -1");
  EXPECT_EQ(r.code, 2) << r.output;
  r = obsctlRun("hil " + kSpec + " --gains " + kGains + " --port /nonexistent/tty --seconds 1");
  EXPECT_EQ(r.code, 2) << r.output;
  r = obsctlRun("simulate " + kSpec + " --gains " + kGains + " --hil --precision float --csv /dev/null");
  EXPECT_EQ(r.code, 2) << r.output;
  const fs::path dir = tempDir("bad");
  std::ofstream(dir / "t.csv") << "step,fresh,lost,y_step,x\n0,1,0,0,\n2,1,0,2,\n";
  r = obsctlRun("simulate " + kSpec + " --gains " + kGains + " --hil --replay " + (dir / "t.csv").string() +
                " --csv " + (dir / "o.csv").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("line 3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "o.csv"));
}

}  // namespace
