// obsctl log as a user runs it: against obsctl simavr --pty running the real firmware, and
// on each error path. Children are owned by ChildProcess guards, so a failing assertion
// leaves no simulator behind.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <thread>

#include "../child_process.hpp"
#include "../fake_firmware_file.hpp"
#include "../run_command.hpp"
#include "fake_board.hpp"
#include "io/firmware_file.hpp"
#include "log/frame_link.hpp"
#include "run/commands.hpp"
#include "serial/pseudo_terminal.hpp"
#include "serial/serial_port.hpp"
#include "trajectory/trajectory.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using obsctl::test::ChildProcess;
using obsctl::trajectory::Trajectory;

using Result = obsctl::test::Outcome;

// The firmware.json of the firmware the tests run: `obsctl log` converts samples with its formats.
const std::string kFirmware = (fs::path(OBSCTL_FIRMWARE_ELF).parent_path() / "gen" / "firmware.json").string();

std::string fakeBoardFirmware() { return obsctl::test::fakeFirmwareFile("obsctl_log_cli_test"); }

// obsctl with these arguments; a `log` gets the firmware's --firmware unless it names one.
Result obsctlRun(const std::string& args) {
  if (args.rfind("log ", 0) == 0 && args.find("--firmware") == std::string::npos)
    return obsctl::test::obsctlExe("log --firmware " + kFirmware + args.substr(3));
  return obsctl::test::obsctlExe(args);
}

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
// apart, more where replies went out between them, and those extra steps add up to at most
// the session's `replies` (a reply may also come before the first sample logged). The
// complete check is the decoder's "0 seq gaps" over every frame, read from the summary line.
void expectSampleSequence(const Trajectory& t, int replies, const std::string& what) {
  std::uint32_t extra = 0;
  for (std::size_t i = 1; i < t.samples.size(); ++i) {
    const std::uint32_t d = t.samples[i].seq - t.samples[i - 1].seq;
    ASSERT_GE(d, 1u) << what << " row " << i;
    extra += d - 1;
  }
  EXPECT_LE(extra, static_cast<std::uint32_t>(replies)) << what;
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
  ChildProcess logger({OBSCTL_EXE, "log", "--firmware", kFirmware, "--port", board.path(), "--csv", csv});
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

// What obsctl simavr --pty's summary says it handed the firmware.
std::uint64_t bytesFromHost(const std::string& bridgeOutput) {
  std::smatch m;
  if (!std::regex_search(bridgeOutput, m, std::regex(R"(, (\d+) from the host)"))) return 0;
  return std::stoull(m[1].str());
}

TEST(LogCli, PtyBridgeLosesNoByteTowardsTheFirmware) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF;
  SimulatedBoard board;
  ASSERT_FALSE(board.path().empty()) << board.process().output();
  obsctl::serial::SerialPort port(board.path(), 1000000);
  obsctl::log::FrameLink link(port);
  const obsctl::run::Command stop = obsctl::run::parseCommand("stop");
  std::set<std::uint16_t> acked;
  std::uint64_t written = 0;
  std::uint16_t seq = 0;
  const auto burst = [&](int commands) {
    std::vector<std::uint8_t> bytes;
    for (int i = 0; i < commands; ++i) {
      const auto w = obsctl::sim::encodeFrame(stop.type, seq++, stop.payload);
      bytes.insert(bytes.end(), w.begin(), w.end());
    }
    port.writeAll(bytes);
    written += bytes.size();
  };
  const auto collect = [&](const obsctl::sim::Frame& f) {
    if (f.type == OBSCTL_PROTO_MSG_ACK) acked.insert(obsctl::run::answeredSeq(f));
  };

  // 200 commands in bursts of 8 (56 bytes, within the firmware's 64-byte RX ring; bursts of
  // 16 or 200 got only about 10 ACKs: the firmware answers commands more slowly than they
  // arrive at line rate and its ring overflows). A lost or altered byte would break a frame,
  // which the firmware counts (crc_errors, rx_errors) and does not ACK.
  for (int b = 0; b < 25; ++b) {
    burst(8);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (acked.size() < seq && std::chrono::steady_clock::now() < deadline) link.receive(20ms, collect);
    ASSERT_EQ(acked.size(), seq) << "burst " << b;
  }
  std::optional<obsctl_proto_status_reply_t> status;
  const auto statusSeq = static_cast<std::uint16_t>(1000);
  const auto statusFrame = obsctl::sim::encodeFrame(OBSCTL_PROTO_MSG_STATUS, statusSeq, {});
  port.writeAll(statusFrame);
  written += statusFrame.size();
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!status && std::chrono::steady_clock::now() < deadline)
    link.receive(20ms, [&](const obsctl::sim::Frame& f) {
      obsctl_proto_status_reply_t r{};
      const obsctl_proto_frame_t v = f.view();
      if (obsctl_proto_decode_status_reply(&v, &r) == OBSCTL_PROTO_OK && r.cmd_seq == statusSeq) status = r;
    });
  ASSERT_TRUE(status);
  EXPECT_EQ(status->crc_errors, 0u);
  EXPECT_EQ(status->rx_errors, 0u);
  EXPECT_EQ(status->drops, 0u);
  EXPECT_EQ(link.stats().corrupt(), 0u);

  // 1,400 bytes in one write, 22 times simavr's 63-byte RX FIFO: the bridge must hold back
  // what the FIFO cannot take and hand over every byte on XON. (The firmware cannot answer
  // that many commands at line rate: its ring overflows, on a board as here.)
  burst(200);
  std::this_thread::sleep_for(500ms);  // 1,400 bytes take 15 ms at 1 Mbaud
  EXPECT_EQ(board.process().stop(SIGTERM), 0);
  EXPECT_EQ(bytesFromHost(board.process().output()), written) << board.process().output();
}

TEST(LogCli, PtyBridgeHoldsBytesForASlowReader) {
  // Three seconds without reading at decimation 5 (about 38 KB, twice what the kernel's pty
  // buffer takes): the bridge's backlog keeps the rest, so nothing is missing afterwards.
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF;
  SimulatedBoard board;
  ASSERT_FALSE(board.path().empty()) << board.process().output();
  obsctl::serial::SerialPort port(board.path(), 1000000);
  obsctl::log::FrameLink link(port);
  std::uint64_t samples = 0;
  std::set<std::uint16_t> acked;
  const auto collect = [&](const obsctl::sim::Frame& f) {
    if (f.type == OBSCTL_PROTO_MSG_ACK) acked.insert(obsctl::run::answeredSeq(f));
    if (f.type == OBSCTL_PROTO_MSG_SAMPLE) ++samples;
  };
  for (const char* c : {"decimation=5", "start"}) {
    const std::uint16_t seq = link.send(obsctl::run::parseCommand(c));
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (!acked.count(seq) && std::chrono::steady_clock::now() < deadline) link.receive(20ms, collect);
    ASSERT_TRUE(acked.count(seq)) << c;
  }
  std::this_thread::sleep_for(3s);
  const auto until = std::chrono::steady_clock::now() + 1s;
  while (std::chrono::steady_clock::now() < until) link.receive(20ms, collect);
  EXPECT_GT(samples, 600u);  // 4 s at 200 samples/s, whatever the scheduler did
  EXPECT_EQ(link.stats().seqGaps, 0u);
  EXPECT_EQ(link.stats().corrupt(), 0u);
  EXPECT_EQ(board.process().stop(SIGTERM), 0);
  EXPECT_NE(board.process().output().find(" bytes to the host (0 dropped)"), std::string::npos)
      << board.process().output();
}

TEST(LogCli, PtyRefusesTheClientsOptions) {
  const Result r = obsctlRun(std::string("simavr ") + OBSCTL_FIRMWARE_ELF + " --pty --csv x.csv");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--csv: does not go with --pty"), std::string::npos) << r.output;
  const Result missing = obsctlRun("simavr /nonexistent/fw.elf --pty --seconds 1");
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("/nonexistent/fw.elf"), std::string::npos) << missing.output;
}

TEST(LogCli, PtyWithSecondsEndsByItself) {
  ASSERT_TRUE(fs::exists(OBSCTL_FIRMWARE_ELF)) << OBSCTL_FIRMWARE_ELF;
  ChildProcess bridge({OBSCTL_EXE, "simavr", OBSCTL_FIRMWARE_ELF, "--pty", "--seconds", "0.5"});
  const auto first = bridge.readLine(20s);
  ASSERT_TRUE(first) << bridge.output();
  EXPECT_EQ(first->rfind("pty: /dev/pts/", 0), 0u) << *first;
  EXPECT_EQ(bridge.wait(), 0) << bridge.output();
  // Nobody read the pty and the firmware, never started, sent nothing: nothing to drop.
  EXPECT_NE(bridge.output().find("s wall (max lag "), std::string::npos) << bridge.output();
  EXPECT_NE(bridge.output().find("0 frames (0 corrupt), 0 bytes to the host (0 dropped), 0 from the host"),
            std::string::npos)
      << bridge.output();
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
  EXPECT_NE(r.output.find("obsctl log: " + pty.slavePath() + ": no PING reply within 0.3 s: not an obsctl firmware"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(csv));  // no layout, no file
}

TEST(LogCli, UnansweredCommandTimesOut) {
  obsctl::test::FakeBoardBehaviour b;
  b.answerCommands = false;
  obsctl::test::FakeBoard board(b);
  const Result r = obsctlRun("log --firmware " + fakeBoardFirmware() + " --port " + board.path() + " --timeout 0.3 --send status");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("ping -> PING_REPLY"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("obsctl log: " + board.path() + ": no reply to 'status' within 0.3 s"), std::string::npos)
      << r.output;
}

// A refused command is not a quiet board: a NAKed START fails the run, a refused argument
// is bad input and writes nothing.
TEST(LogCli, RefusedCommandsFailTheRun) {
  const fs::path dir = tempDir("nak");
  {
    obsctl::test::FakeBoardBehaviour b;
    b.nak[OBSCTL_PROTO_MSG_START] = OBSCTL_PROTO_NAK_UNKNOWN_TYPE;
    obsctl::test::FakeBoard board(b);
    const Result r = obsctlRun("log --firmware " + fakeBoardFirmware() + " --port " + board.path() + " --seconds 0.5 --csv " + (dir / "start.csv").string());
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("obsctl log: " + board.path() + ": the firmware refused 'start': NAK UNKNOWN_TYPE"),
              std::string::npos)
        << r.output;
  }
  {
    obsctl::test::FakeBoardBehaviour b;
    b.nak[OBSCTL_PROTO_MSG_SET_SCENARIO] = OBSCTL_PROTO_NAK_BAD_ARGUMENT;
    obsctl::test::FakeBoard board(b);
    const Result r = obsctlRun("log --firmware " + fakeBoardFirmware() + " --port " + board.path() + " --seconds 0.5 --send scenario=99 --send start --csv " +
                               (dir / "arg.csv").string());
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("refused 'scenario=99': NAK BAD_ARGUMENT"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "arg.csv"));
  }
}

// A board speaking another protocol version would be read with the wrong frame layout.
TEST(LogCli, OtherProtocolVersionIsRefused) {
  obsctl::test::FakeBoardBehaviour b;
  b.version = OBSCTL_PROTO_VERSION + 1;
  obsctl::test::FakeBoard board(b);
  const fs::path csv = tempDir("version") / "v.csv";
  const Result r = obsctlRun("log --firmware " + fakeBoardFirmware() + " --port " + board.path() + " --seconds 0.5 --csv " + csv.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("PING_REPLY: the firmware speaks protocol version " + std::to_string(OBSCTL_PROTO_VERSION + 1)),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(csv));
}

TEST(LogCli, CorruptFrameFailsTheRunUnlessTolerated) {
  obsctl::test::FakeBoardBehaviour b;
  b.corruptSteps = {100};
  b.stopAfterSamples = 50;
  const fs::path dir = tempDir("corrupt");
  for (const bool tolerate : {false, true}) {
    obsctl::test::FakeBoard board(b);
    const std::string csv = (dir / (tolerate ? "t.csv" : "f.csv")).string();
    const Result r = obsctlRun("log --firmware " + fakeBoardFirmware() + " --port " + board.path() + " --seconds 1 --csv " + csv +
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
