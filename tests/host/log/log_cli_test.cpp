// obsctl log as a user runs it: against obsctl simavr --pty running the real firmware, and
// on each error path. Children are owned by ChildProcess guards, so a failing assertion
// leaves no simulator behind.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "../child_process.hpp"
#include "../run_command.hpp"
#include "fake_board.hpp"
#include "serial/pseudo_terminal.hpp"
#include "serial/serial_port.hpp"
#include "trajectory/trajectory.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using obsctl::test::ChildProcess;
using obsctl::trajectory::Trajectory;

using Result = obsctl::test::Outcome;

Result obsctlRun(const std::string& args) { return obsctl::test::obsctlExe(args); }

fs::path tempDir(const std::string& name) { return obsctl::test::scratchDir("obsctl_log_cli_test", name); }

// The firmware on a pty until the guard goes.
class SimulatedBoard {
 public:
  SimulatedBoard() : child_({OBSCTL_EXE, "simavr", OBSCTL_FIRMWARE_ELF, "--pty"}) {
    if (auto line = child_.readLine(20s); line && line->rfind("pty: ", 0) == 0) path_ = line->substr(5);
  }
  const std::string& path() const { return path_; }
  ChildProcess& process() { return child_; }

 private:
  ChildProcess child_;
  std::string path_;
};

// Samples share the firmware's frame sequence with the replies: consecutive samples are 1
// apart, or 2 where one reply went out between them (at most `replies` times: a reply may
// also come before the first sample logged). The complete check is the decoder's "0 seq
// gaps" over every frame, read from the summary line.
void expectSampleSequence(const Trajectory& t, int replies, const std::string& what) {
  int twos = 0;
  for (std::size_t i = 1; i < t.samples.size(); ++i) {
    const std::uint32_t d = t.samples[i].seq - t.samples[i - 1].seq;
    ASSERT_TRUE(d == 1 || d == 2) << what << " row " << i << ": seq jumps by " << d;
    twos += d == 2;
  }
  EXPECT_LE(twos, replies) << what;
}

// Step spacing of each row after the first.
std::vector<std::uint32_t> spacings(const Trajectory& t) {
  std::vector<std::uint32_t> d;
  for (std::size_t i = 1; i < t.samples.size(); ++i) d.push_back(t.samples[i].step - t.samples[i - 1].step);
  return d;
}

const std::regex kCleanSummary(R"(log: (\d+) frames \((\d+) samples\), 0 corrupt, 0 seq gaps, 0 overruns, 0 drops in )");

TEST(LogCli, SimavrPtyEveryFrameInOrderAndDecimationTakesEffectMidRun) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF;
  SimulatedBoard board;
  ASSERT_FALSE(board.path().empty()) << board.process().output();
  const fs::path dir = tempDir("pty");

  // First session: START, three seconds at the firmware's decimation of 10 (the bridge is
  // paced to wall time, so a loaded machine simulates less of it: the counts below only
  // say the stream was not starved, with room for a machine at a third of real time).
  const std::string a = (dir / "a.csv").string();
  const Result first = obsctlRun("log --port " + board.path() + " --seconds 3 --csv " + a);
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_NE(first.output.find("ping -> PING_REPLY version " + std::to_string(OBSCTL_PROTO_VERSION) + " n=4 m=1 p=2"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("start -> ACK"), std::string::npos) << first.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(first.output, m, kCleanSummary)) << first.output;
  const Trajectory ta = obsctl::trajectory::readCsv(a);
  EXPECT_EQ(std::to_string(ta.samples.size()), m[2].str());
  EXPECT_EQ(ta.n, 4);
  EXPECT_EQ(ta.p, 2);
  // 3 s of wall time at 100 samples/s.
  ASSERT_GT(ta.samples.size(), 100u);
  EXPECT_EQ(ta.samples.front().step, 0u);
  EXPECT_EQ(ta.samples.front().x[0], 0.5);  // the spec's x0: the log starts at the first step
  expectSampleSequence(ta, 0, "first session");  // PING and START answered before streaming
  for (const std::uint32_t d : spacings(ta)) ASSERT_EQ(d, 10u);

  // Second session, onto the firmware still streaming: decimation=5 mid-run.
  const std::string b = (dir / "b.csv").string();
  const Result second = obsctlRun("log --port " + board.path() + " --seconds 2.5 --send decimation=5 --csv " + b);
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_NE(second.output.find("decimation=5 -> ACK"), std::string::npos) << second.output;
  ASSERT_TRUE(std::regex_search(second.output, m, kCleanSummary)) << second.output;
  const Trajectory tb = obsctl::trajectory::readCsv(b);
  ASSERT_GT(tb.samples.size(), 100u);
  expectSampleSequence(tb, 2, "second session");  // PING and decimation=5 answered mid-stream
  EXPECT_GT(tb.samples.front().step, ta.samples.back().step);  // the firmware kept running
  // Spacing 10 until the command lands, 5 from then on, and nothing else.
  const auto d = spacings(tb);
  const auto firstFive = std::find(d.begin(), d.end(), 5u);
  ASSERT_NE(firstFive, d.end());
  EXPECT_TRUE(std::all_of(d.begin(), firstFive, [](std::uint32_t s) { return s == 10u; }));
  EXPECT_TRUE(std::all_of(firstFive, d.end(), [](std::uint32_t s) { return s == 5u; }));
  EXPECT_GT(d.end() - firstFive, 100);

  // The bridge ends cleanly on SIGTERM and says what it did.
  EXPECT_EQ(board.process().stop(SIGTERM), 0) << board.process().output();
  const std::string out = board.process().output();
  EXPECT_TRUE(std::regex_search(out, std::regex(R"(simavr --pty: [\d.]+ s simulated in [\d.]+ s wall .* \(0 corrupt\))")))
      << out;
}

TEST(LogCli, SigintEndsTheLogWithACompleteCsv) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF;
  SimulatedBoard board;
  ASSERT_FALSE(board.path().empty()) << board.process().output();
  const fs::path dir = tempDir("sigint");
  const std::string csv = (dir / "run.csv").string();
  ChildProcess logger({OBSCTL_EXE, "log", "--port", board.path(), "--csv", csv});
  std::optional<std::string> line;
  while ((line = logger.readLine(20s)) && line->find("start -> ") == std::string::npos) {
  }
  ASSERT_TRUE(line) << logger.output();
  std::this_thread::sleep_for(1s);  // some data; the amount is not asserted
  EXPECT_EQ(logger.stop(SIGINT), 0) << logger.output();
  const std::string out = logger.output();
  EXPECT_NE(out.find("obsctl log: SIGINT: stopping"), std::string::npos) << out;
  EXPECT_TRUE(std::regex_search(out, kCleanSummary)) << out;
  const Trajectory t = obsctl::trajectory::readCsv(csv);
  EXPECT_GT(t.samples.size(), 10u);
  expectSampleSequence(t, 0, "interrupted log");
  // Written atomically: nothing but the CSV in the directory.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
}

TEST(LogCli, MissingPortIsBadInput) {
  const Result r = obsctlRun("log --port /dev/obsctl-no-such-port --seconds 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output, "obsctl log: /dev/obsctl-no-such-port: no such port\n");
}

TEST(LogCli, RegularFileIsBadInput) {
  const fs::path file = tempDir("file") / "not-a-port";
  std::ofstream(file) << "x";
  const Result r = obsctlRun("log --port " + file.string() + " --seconds 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output, "obsctl log: " + file.string() + ": is a regular file, not a serial port\n");
}

TEST(LogCli, PortInUseIsARunFailure) {
  obsctl::serial::PseudoTerminal pty;
  obsctl::serial::SerialPort holder(pty.slavePath(), 1000000);
  const Result r = obsctlRun("log --port " + pty.slavePath() + " --seconds 1");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_EQ(r.output, "obsctl log: " + pty.slavePath() + ": in use by another process (locked)\n");
}

TEST(LogCli, BaudZeroIsBadInput) {
  // A pty takes every positive rate; 0 is refused by the port itself.
  obsctl::serial::PseudoTerminal pty;
  const Result r = obsctlRun("log --port " + pty.slavePath() + " --baud 0 --seconds 1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output, "obsctl log: " + pty.slavePath() + ": baud 0 is not a rate\n");
}

TEST(LogCli, BadSendIsBadInput) {
  obsctl::serial::PseudoTerminal pty;
  const Result r = obsctlRun("log --port " + pty.slavePath() + " --send launch");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--send: launch: unknown command"), std::string::npos) << r.output;
}

TEST(LogCli, SilentPortTimesOut) {
  obsctl::serial::PseudoTerminal pty;  // nobody answers
  const fs::path csv = tempDir("silent") / "x.csv";
  const Result r = obsctlRun("log --port " + pty.slavePath() + " --timeout 0.3 --csv " + csv.string());
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("obsctl log: " + pty.slavePath() + ": no PING reply within 0.3"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(csv));  // no layout, no file
}

TEST(LogCli, UnansweredCommandTimesOut) {
  obsctl::test::FakeBoardBehaviour b;
  b.answerCommands = false;
  obsctl::test::FakeBoard board(b);
  const Result r = obsctlRun("log --port " + board.path() + " --timeout 0.3 --send status");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("ping -> PING_REPLY"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("obsctl log: " + board.path() + ": no reply to 'status' within 0.3 s"), std::string::npos)
      << r.output;
}

TEST(LogCli, CorruptFrameFailsTheRunUnlessTolerated) {
  obsctl::test::FakeBoardBehaviour b;
  b.corruptSteps = {100};
  b.stopAfterSamples = 50;
  const fs::path dir = tempDir("corrupt");
  for (const bool tolerate : {false, true}) {
    obsctl::test::FakeBoard board(b);
    const std::string csv = (dir / (tolerate ? "t.csv" : "f.csv")).string();
    const Result r = obsctlRun("log --port " + board.path() + " --seconds 1 --csv " + csv +
                               (tolerate ? " --tolerate corrupt --tolerate gap" : ""));
    EXPECT_EQ(r.code, tolerate ? 0 : 1) << r.output;
    EXPECT_NE(r.output.find("(49 samples), 1 corrupt, 1 seq gaps"), std::string::npos) << r.output;
    if (!tolerate) {
      EXPECT_NE(r.output.find("1 corrupt frame(s) (--tolerate corrupt to accept)"), std::string::npos) << r.output;
    }
    const Trajectory t = obsctl::trajectory::readCsv(csv);
    ASSERT_EQ(t.samples.size(), 49u);
    for (const auto& row : t.samples) EXPECT_NE(row.step, 100u);
  }
}

}  // namespace
