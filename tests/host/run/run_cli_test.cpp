// obsctl simavr and obsctl compare as a user runs them: the real firmware ELF, exit codes,
// files, the summary line.
#include <gtest/gtest.h>

#include "../run_command.hpp"
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "trajectory/trajectory.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
};

Result run(const std::string& args) {
  const obsctl::test::Outcome o = obsctl::test::runCommand(std::string(OBSCTL_EXE) + " " + args + " 2>&1");
  return {o.code, o.output};
}

fs::path tempDir() {
  const fs::path dir = fs::temp_directory_path() / ("obsctl_run_cli_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

obsctl::trajectory::Trajectory offsetCopy(const obsctl::trajectory::Trajectory& t, double offset, std::uint32_t from) {
  auto c = t;
  for (auto& s : c.samples)
    if (s.step >= from) s.x[0] += offset;
  return c;
}

TEST(SimavrCli, TwoSecondsOfTheRealFirmware) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF;
  const fs::path dir = tempDir();
  const std::string csv = (dir / "fw.csv").string();
  const std::string pins = (dir / "pins.csv").string();
  const std::string vcd = (dir / "fw.vcd").string();
  const Result r = run(std::string("simavr ") + OBSCTL_FIRMWARE_ELF + " --seconds 2 --csv " + csv + " --pins-csv " +
                       pins + " --vcd " + vcd);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("start -> ACK"), std::string::npos) << r.out;
  const std::regex summary(R"(simavr: (\d+) frames \((\d+) samples\), 0 corrupt, 0 seq gaps, 0 overruns, 0 drops, cycles/step min \d+ median \d+ max \d+, 2\.000 s simulated in [\d.]+ s wall \([\d.]+ simulated MHz\))");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, summary)) << r.out;

  const auto t = obsctl::trajectory::readCsv(csv);
  EXPECT_EQ(t.n, 4);
  EXPECT_EQ(t.m, 1);
  EXPECT_EQ(t.p, 2);
  EXPECT_EQ(std::to_string(t.samples.size()), m[2].str());
  EXPECT_NEAR(static_cast<double>(t.samples.size()), 200.0, 2.0);  // 1 kHz, decimation 10
  ASSERT_FALSE(t.samples.empty());
  EXPECT_EQ(t.samples[0].step, 0u);
  EXPECT_EQ(t.samples[0].x[0], 0.5);  // x0 of the spec
  for (std::size_t i = 1; i < t.samples.size(); ++i) {
    ASSERT_EQ(t.samples[i].step - t.samples[i - 1].step, 10u);
    ASSERT_EQ(t.samples[i].seq - t.samples[i - 1].seq, 1u);
    ASSERT_LT(t.samples[i].cycles, 16000u);
  }

  std::ifstream pinsIn(pins);
  std::string header;
  std::getline(pinsIn, header);
  EXPECT_EQ(header, "t,x1_duty,x1_value,x1_v,xhat1_duty,xhat1_value,xhat1_v,x3_duty,x3_value,x3_v,xhat3_duty,xhat3_value,xhat3_v");
  std::size_t rows = 0;
  for (std::string line; std::getline(pinsIn, line);) ++rows;
  EXPECT_EQ(rows, 2001u);  // 1 ms, both ends

  std::ifstream vcdIn(vcd);
  std::string text((std::istreambuf_iterator<char>(vcdIn)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("$version", 0), 0u);
  EXPECT_NE(text.find("$var wire 1 ! D6_x1 $end"), std::string::npos);
  // Ends at 2 s, or as the instruction running then ends: simavr stops between instructions,
  // and the longest (CALL, RET, RETI) take 4 cycles, 250,000 ps at 16 MHz.
  const std::size_t lastStamp = text.rfind("\n#");
  ASSERT_NE(lastStamp, std::string::npos);
  const std::uint64_t endPs = std::stoull(text.substr(lastStamp + 2));
  EXPECT_GE(endPs, 2000000000000ull);
  EXPECT_LE(endPs, 2000000000000ull + 4 * 62500ull);

  // compare: the run against itself, then against a copy with a known offset.
  Result same = run("compare " + csv + " " + csv);
  EXPECT_EQ(same.code, 0) << same.out;
  EXPECT_NE(same.out.find("within tolerance"), std::string::npos);
  const std::string shifted = (dir / "shifted.csv").string();
  obsctl::trajectory::writeCsv(shifted, offsetCopy(t, 0.25, 500));
  Result over = run("compare " + csv + " " + shifted + " --tol 0.01");
  EXPECT_EQ(over.code, 1) << over.out;
  EXPECT_TRUE(std::regex_search(over.out, std::regex(R"(\nx1\s+0\.25\s+\d+\s+[\d.]+\s+[\d.]+\s+500\n)"))) << over.out;
}

TEST(SimavrCli, SendsTheGivenCommandsInOrder) {
  const Result r = run(std::string("simavr ") + OBSCTL_FIRMWARE_ELF +
                       " --seconds 0.3 --send scenario=2 --send decimation=5 --send start --send status --send scenario=9");
  // The last one is refused for its argument: every reply is shown, and the run is bad input.
  ASSERT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("obsctl simavr: the firmware refused 'scenario=9': NAK BAD_ARGUMENT"), std::string::npos) << r.out;
  const auto a = r.out.find("scenario=2 -> ACK");
  const auto b = r.out.find("decimation=5 -> ACK");
  const auto c = r.out.find("start -> ACK");
  const auto d = r.out.find("status -> STATUS_REPLY running scenario 2 decimation 5");
  const auto e = r.out.find("scenario=9 -> NAK BAD_ARGUMENT");
  ASSERT_NE(e, std::string::npos) << r.out;
  EXPECT_TRUE(a < b && b < c && c < d && d < e) << r.out;
}

TEST(SimavrCli, StoppedFirmwareSendsNoSamples) {
  const fs::path csv = tempDir() / "stopped.csv";
  const Result r = run(std::string("simavr ") + OBSCTL_FIRMWARE_ELF + " --seconds 0.2 --send status --csv " + csv.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("(0 samples)"), std::string::npos) << r.out;
  EXPECT_TRUE(obsctl::trajectory::readCsv(csv.string()).samples.empty());
}

TEST(SimavrCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = tempDir();
  const fs::path csv = dir / "never.csv";
  fs::remove(csv);
  EXPECT_EQ(run(std::string("simavr ") + OBSCTL_FIRMWARE_ELF + " --send launch --csv " + csv.string()).code, 2);
  EXPECT_EQ(run(std::string("simavr ") + OBSCTL_FIRMWARE_ELF + " --scenario loud --csv " + csv.string()).code, 2);
  EXPECT_EQ(run(std::string("simavr ") + OBSCTL_FIRMWARE_ELF + " --seconds -1 --csv " + csv.string()).code, 2);
  EXPECT_EQ(run("simavr " + (dir / "missing.elf").string() + " --csv " + csv.string()).code, 2);
  EXPECT_FALSE(fs::exists(csv));
}

TEST(CompareCli, MalformedFileExitsTwoNamingLineAndColumn) {
  const fs::path dir = tempDir();
  const fs::path good = dir / "good.csv";
  const fs::path bad = dir / "bad.csv";
  {
    std::ofstream(good) << "seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,3,4,5,6,7\n";
    std::ofstream(bad) << "seq,step,t,x1,xhat1,u1,y1,cycles,overruns,dropped\n0,0,0,1,2,x,4,5,6,7\n";
  }
  const Result r = run("compare " + good.string() + " " + bad.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("line 2 column 6 (u1)"), std::string::npos) << r.out;
  EXPECT_EQ(run("compare " + good.string() + " " + good.string()).code, 0);
}

}  // namespace
