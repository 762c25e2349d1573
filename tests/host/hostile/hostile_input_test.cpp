// The promise of docs/input-promise.md, checked on the obsctl executable with hostile
// input: the corpus in corpus/ (small files, one hostile change each, the first line or a
// .expect file naming what the message must say) and inputs generated here (large files,
// deep nesting, damaged ELFs, bad option values). Every case must end without a signal or
// a hang, with exit 2 (bad input) unless it says otherwise, with exactly one line on
// stderr, and with nothing new left in its folder.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../run_command.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(OBSCTL_SOURCE_DIR) / "tests/host/hostile/corpus";
const std::string kSpec = OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml";
const std::string kPaperGains = OBSCTL_SOURCE_DIR "/specs/paper_gains.json";
const std::string kElf = OBSCTL_FIRMWARE_ELF;
// The header beside the ELF gives the loop rate; damaged copies live elsewhere.
const std::string kFirmwareFile = (fs::path(OBSCTL_FIRMWARE_ELF).parent_path() / "gen/firmware.json").string();
constexpr int kTimeoutSeconds = 300;  // a hang, not a slow machine

struct Outcome {
  int code = -1;        // exit code, -1 when it did not exit
  int signal = 0;       // the signal that ended it, 0 when it exited
  bool timedOut = false;
  std::string out, err;
};

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void writeBytes(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

fs::path scratch(const std::string& name) { return obsctl::test::scratchDir("hostile_input_test", name); }

// obsctl with these arguments, stdout and stderr apart, killed after kTimeoutSeconds.
Outcome obsctl(const std::vector<std::string>& args, const fs::path& work) {
  const fs::path outPath = work / ".stdout", errPath = work / ".stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(err, STDERR_FILENO);
    std::vector<char*> argv;
    std::string exe = OBSCTL_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome r;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(kTimeoutSeconds);
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      r.timedOut = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!r.timedOut) {
    if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  }
  r.out = readText(outPath);
  r.err = readText(errPath);
  fs::remove(outPath);
  fs::remove(errPath);
  return r;
}

// Every entry under dir (the test's own files included), to see that a run added none.
std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

std::size_t lines(const std::string& text) { return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')); }

std::string show(const std::vector<std::string>& args, const Outcome& r) {
  std::string s = "obsctl";
  for (const auto& a : args) s += " " + (a.size() > 120 ? a.substr(0, 120) + "..." : a);
  return s + "\n  exit " + std::to_string(r.code) + (r.signal ? " signal " + std::to_string(r.signal) : "") +
         (r.timedOut ? " TIMED OUT" : "") + "\n  stderr: " + r.err.substr(0, 2000) + "\n  stdout: " + r.out.substr(0, 2000);
}

// The promise for one run in its own folder `work`: no signal, no hang, the expected exit
// code; on failure one stderr line holding `expect` and no new file in work.
Outcome expectPromise(const std::vector<std::string>& args, const fs::path& work, int expectedCode = 2,
                  const std::string& expect = "") {
  const std::set<std::string> before = entries(work);
  const Outcome r = obsctl(args, work);
  EXPECT_FALSE(r.timedOut) << show(args, r);
  EXPECT_EQ(r.signal, 0) << show(args, r);
  EXPECT_EQ(r.code, expectedCode) << show(args, r);
  if (expectedCode != 0) {
    EXPECT_EQ(lines(r.err), 1u) << "one line per message\n" << show(args, r);
    EXPECT_NE(r.err.rfind("obsctl", 0), std::string::npos) << show(args, r);
    if (!expect.empty()) {
      EXPECT_NE(r.err.find(expect), std::string::npos) << "expected '" << expect << "'\n" << show(args, r);
    }
    EXPECT_EQ(entries(work), before) << "files left behind\n" << show(args, r);
  }
  return r;
}

std::vector<fs::path> corpus(const std::string& kind, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(kCorpus / kind))
    if (e.path().extension() == ext) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string firstLineExpect(const fs::path& p) {
  std::istringstream in(readText(p));
  std::string line;
  std::getline(in, line);
  const std::string tag = "# expect: ";
  return line.rfind(tag, 0) == 0 ? line.substr(tag.size()) : "";
}

// ---- specs ---------------------------------------------------------------------------

TEST(HostileInput, SpecCorpusIsRefused) {
  const auto files = corpus("spec", ".toml");
  ASSERT_GE(files.size(), 20u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const fs::path work = scratch("spec_" + file.stem().string());
    const std::string expect = firstLineExpect(file);
    ASSERT_FALSE(expect.empty()) << file << " has no '# expect:' line";
    expectPromise({"synth", file.string(), "-o", (work / "out").string()}, work, 2, expect);
    expectPromise({"verify", file.string(), "--gains", kPaperGains}, work, 2, expect);
  }
}

std::string robotWith(const std::string& from, const std::string& to) {
  std::string text = readText(kSpec);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string repeated(const std::string& s, std::size_t n) {
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += s;
  return out;
}

// Too large to keep as files: nesting thousands deep (it overflowed GiNaC's stack, and
// nested sin( took minutes), expressions past the length limit, files past the size limit.
TEST(HostileInput, GeneratedSpecsAreRefused) {
  const fs::path work = scratch("generated_specs");
  const std::string f4 = "\"gamma*sin(x3)\"";
  const std::vector<std::pair<std::string, std::string>> cases = {
      // Each within the length limit, so that the depth is what refuses it.
      {"parens", robotWith(f4, "\"" + repeated("(", 4900) + "x3" + repeated(")", 4900) + "\"")},
      {"minus", robotWith(f4, "\"" + repeated("-", 9900) + "x3\"")},
      {"minus_spaced", robotWith(f4, "\"" + repeated("- ", 4900) + "x3\"")},
      {"sin", robotWith(f4, "\"" + repeated("sin(", 1900) + "x3" + repeated(")", 1900) + "\"")},
      {"parameter", robotWith("gamma = 3.33", "gamma = \"" + repeated("(", 4900) + "1" + repeated(")", 4900) + "\"")},
      {"matrix_entry", robotWith("[0.0], [1.0], [0.0], [0.5]]", "[\"" + repeated("-", 5000) + "1\"], [1.0], [0.0], [0.5]]")},
  };
  for (const auto& [name, text] : cases) {
    SCOPED_TRACE(name);
    const fs::path file = work / (name + ".toml");
    writeBytes(file, text);
    expectPromise({"synth", file.string(), "-o", (work / "out").string()}, work, 2, "nested deeper than 64");
  }
  const fs::path longExpr = work / "long.toml";
  writeBytes(longExpr, robotWith(f4, "\"x3" + repeated("+x3", 4000) + "\""));
  expectPromise({"synth", longExpr.string(), "-o", (work / "out").string()}, work, 2, "longer than 10000 characters");
  const fs::path big = work / "big.toml";
  writeBytes(big, readText(kSpec) + "\n" + repeated("# padding padding padding padding padding padding padding\n", 40000));
  expectPromise({"synth", big.string(), "-o", (work / "out").string()}, work, 2, "larger than the limit");
  expectPromise({"synth", "/dev/zero", "-o", (work / "out").string()}, work, 2, "larger than the limit");
  expectPromise({"verify", "/dev/zero", "--gains", kPaperGains}, work, 2, "larger than the limit");
  expectPromise({"synth", work.string(), "-o", (work / "out").string()}, work, 2, "cannot read");
}

// Inside every limit, yet extreme: these specs are valid, so each ends in a verdict, gains
// (exit 0) or none (exit 3, nothing written), and never in an internal error. Before the
// exact check refused asymmetric blocks itself, R = -1e3 stopped it with exit 1.
TEST(HostileInput, ExtremeValidSpecsEndInAVerdict) {
  const fs::path work = scratch("extreme");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"R_negative", robotWith("R = [[0.01]]", "R = [[-1e3]]")},
      {"R_very_negative", robotWith("R = [[0.01]]", "R = [[-1e9]]")},
      {"Q_huge", robotWith("Q = 0.001", "Q = 1e9")},
      {"B_huge", robotWith("B = [[0.0], [1.0], [0.0], [0.5]]", "B = [[0.0], [1e9], [0.0], [0.5]]")},
      {"A_huge", robotWith("[-10.0,   1.0,   0.0,  0.0]", "[1e9, 1e9, 1e9, 1e9]")},
      {"gamma_huge", robotWith("gamma = 3.33 ", "gamma = 1e9 ")},
      {"K_max_tiny", robotWith("K_max = 100.0", "K_max = 1e-20")},
      {"L_max_tiny", robotWith("L_max = 200.0", "L_max = 1e-300")},
      {"strictness_huge", robotWith("strictness = 1e-6", "strictness = 1e9")},
      {"verify_margin_huge", robotWith("verify_margin = 1e-9", "verify_margin = 1e9")},
  };
  for (const auto& [name, text] : cases) {
    SCOPED_TRACE(name);
    const fs::path file = work / (name + ".toml");
    writeBytes(file, text);
    const std::vector<std::string> args = {"synth", file.string(), "-o", (work / "out").string()};
    const std::set<std::string> before = entries(work);
    const Outcome r = obsctl(args, work);
    EXPECT_FALSE(r.timedOut) << show(args, r);
    EXPECT_EQ(r.signal, 0) << show(args, r);
    EXPECT_TRUE(r.code == 0 || r.code == 3) << show(args, r);
    if (r.code == 3) {
      EXPECT_EQ(entries(work), before) << show(args, r);
    }
    fs::remove_all(work / "out");
  }
}

// ---- gains files ----------------------------------------------------------------------

TEST(HostileInput, GainsCorpusIsRefused) {
  const auto files = corpus("gains", ".json");
  ASSERT_GE(files.size(), 8u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const fs::path work = scratch("gains_" + file.stem().string());
    std::string expect = readText(fs::path(file).replace_extension(".expect"));
    while (!expect.empty() && expect.back() == '\n') expect.pop_back();
    ASSERT_FALSE(expect.empty()) << file << " has no .expect";
    expectPromise({"verify", kSpec, "--gains", file.string()}, work, 2, expect);
    expectPromise({"simulate", kSpec, "--gains", file.string(), "--csv", (work / "t.csv").string(), "--seconds", "0.01"},
                  work, 2, expect);
  }
  const fs::path work = scratch("gains_generated");
  const fs::path big = work / "big.json";
  writeBytes(big, "{\"K\": [[1, 2, 3, 4]], \"pad\": \"" + std::string(2u << 20, 'x') + "\"}");
  expectPromise({"verify", kSpec, "--gains", big.string()}, work, 2, "larger than the limit");
  expectPromise({"verify", kSpec, "--gains", "/dev/zero"}, work, 2, "larger than the limit");
}

// obsctl rate-check reads the sampled-data verdict of a gains file, as the firmware build
// runs it: every gains file of the corpus is refused (none carries a verdict, or it is
// malformed), and so is each file of corpus/rate_check/, whose .expect gives the exit code
// (2, or 3 for a verdict whose reason is of the wrong type) and the text.
TEST(HostileInput, RateCheckRefusesWhatItCannotRead) {
  const fs::path work = scratch("rate_check");
  for (const fs::path& file : corpus("gains", ".json")) {
    SCOPED_TRACE(file.filename().string());
    expectPromise({"rate-check", file.string()}, work, 2, file.filename().string());
  }
  const auto files = corpus("rate_check", ".json");
  ASSERT_GE(files.size(), 6u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    std::istringstream expect(readText(fs::path(file).replace_extension(".expect")));
    int code = 0;
    std::string text;
    expect >> code >> std::ws;
    std::getline(expect, text);
    ASSERT_FALSE(text.empty()) << file << " has no .expect";
    const std::vector<std::string> args = {"rate-check", file.string()};
    if (code == 2) {
      expectPromise(args, work, 2, text);
      continue;
    }
    const Outcome r = obsctl(args, work);
    EXPECT_EQ(r.signal, 0) << show(args, r);
    EXPECT_EQ(r.code, code) << show(args, r);
    EXPECT_EQ(lines(r.err), 1u) << show(args, r);
    EXPECT_NE(r.err.find(text), std::string::npos) << show(args, r);
  }
  expectPromise({"rate-check", "/dev/zero"}, work, 2, "larger than the limit");
  expectPromise({"rate-check", work.string()}, work, 2, "cannot read");
}

// ---- campaign files ---------------------------------------------------------------------

// Each file of corpus/campaign/ is a valid campaign (the robot's spec and the paper's
// gains, named relative to the file) with one hostile change and a first line naming what
// the message must say. Before the file limits, a spec or gains of /dev/zero was read for
// ever; before the magnitude limit, starts and mismatches of 1e300 ran into records of NaN.
TEST(HostileInput, CampaignCorpusIsRefused) {
  const auto files = corpus("campaign", ".toml");
  ASSERT_GE(files.size(), 15u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const fs::path work = scratch("campaign_" + file.stem().string());
    const std::string expect = firstLineExpect(file);
    ASSERT_FALSE(expect.empty()) << file << " has no '# expect:' line";
    expectPromise({"campaign", file.string(), "-o", (work / "out").string()}, work, 2, expect);
  }
  const fs::path work = scratch("campaign_generated");
  const fs::path any = files.front();
  expectPromise({"campaign", "/dev/zero", "-o", (work / "out").string()}, work, 2, "larger than the limit");
  expectPromise({"campaign", any.string(), "--gains", "/dev/zero", "-o", (work / "out").string()}, work, 2, "larger than the limit");
  const struct {
    std::vector<std::string> flags;
    std::string expect;
  } options[] = {
      {{"--index", "5", "--count", "2"}, "--index"},
      {{"--count", "0"}, "--count"},
      {{"--count", "99999999999999999999"}, "--count"},
      {{"--run", "-1"}, "--run"},
      {{"--run", "99999999999999999999"}, "--run"},
  };
  // A valid campaign for the option checks.
  const fs::path valid = work / "valid.toml";
  writeBytes(valid, "spec = \"" + kSpec + "\"\ngains = \"" + kPaperGains + "\"\nruns = 4\nseed = 1\nseconds = 0.1\n");
  for (const auto& o : options) {
    std::vector<std::string> args = {"campaign", valid.string(), "-o", (work / "out").string()};
    args.insert(args.end(), o.flags.begin(), o.flags.end());
    SCOPED_TRACE(o.flags.front() + " " + o.flags.back());
    expectPromise(args, work, 2, o.expect);
  }
}

// ---- the virtual board ------------------------------------------------------------------

// obsctl board reads a bootloader HEX and a kept flash file, and runs a pty for --seconds
// slices of --pty-slice: each bad value is refused before the pty opens. /dev/zero as
// either file was read for ever, and --seconds inf or 1e300 ended the session at once
// with exit 0 (an out-of-range double-to-integer conversion).
TEST(HostileInput, BoardRefusesBadFilesAndOptions) {
  const fs::path work = scratch("board");
  const fs::path lowHex = work / "low.hex", garbage = work / "garbage.hex", badSum = work / "sum.hex", small = work / "small.bin";
  writeBytes(lowHex, ":0400000001020304F2\n:00000001FF\n");  // at 0x0000, outside the boot section
  writeBytes(garbage, std::string("\x7f" "ELF\x01\x01\x00\xff\n", 9));
  writeBytes(badSum, ":0400000001020304F3\n:00000001FF\n");
  writeBytes(small, std::string(100, '\xff'));
  const struct {
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {{"--bootloader", "/dev/zero"}, "larger than the limit"},
      {{"--bootloader", work.string()}, "cannot read the HEX file"},
      {{"--bootloader", (work / "none.hex").string()}, "none.hex"},
      {{"--bootloader", lowHex.string()}, "does not fit"},
      {{"--bootloader", garbage.string()}, "not an Intel HEX record"},
      {{"--bootloader", badSum.string()}, "checksum mismatch"},
      {{"--flash-file", "/dev/zero"}, "is larger than a duemilanove's 32768-byte flash"},
      {{"--flash-file", small.string()}, "is 100 bytes"},
      {{"--flash-file", (work / "no" / "such" / "folder.bin").string()}, "does not exist"},
      {{"--seconds", "inf"}, "--seconds"},
      {{"--seconds", "1e300"}, "--seconds"},
      {{"--seconds", "nan"}, "--seconds"},
      {{"--seconds", "-1"}, "--seconds"},
      {{"--pty-slice", "inf"}, "--pty-slice"},
      {{"--pty-slice", "1e-300"}, "--pty-slice"},
      {{"--board", "mega"}, "unknown board"},
  };
  for (const auto& c : cases) {
    // As --name=value: a value such as -1 must not read as an option.
    const std::vector<std::string> args = {"board", "--pty", c.args[0] + "=" + c.args[1]};
    SCOPED_TRACE(c.args[0] + " " + c.args[1]);
    expectPromise(args, work, 2, c.expect);
  }
}

// ---- trajectory CSVs ------------------------------------------------------------------

std::string csvHeader() { return "seq,step,t,x1,x2,x3,x4,xhat1,xhat2,xhat3,xhat4,u1,y1,y2,cycles,overruns,dropped\n"; }

std::string csvRows(std::size_t from, std::size_t to) {
  std::string s;
  for (std::size_t k = from; k < to; ++k) {
    const std::string v = std::to_string(0.001 * static_cast<double>(k));
    s += std::to_string(k) + "," + std::to_string(10 * k) + "," + std::to_string(0.01 * static_cast<double>(k));
    for (int i = 0; i < 11; ++i) s += "," + v;
    s += ",100,0,0\n";
  }
  return s;
}

TEST(HostileInput, CompareRefusesWhatItCannotJudge) {
  const fs::path work = scratch("compare");
  const fs::path full = work / "full.csv", two = work / "two.csv", shifted = work / "shifted.csv";
  writeBytes(full, csvHeader() + csvRows(0, 1000));
  writeBytes(two, csvHeader() + csvRows(0, 2));
  writeBytes(shifted, csvHeader() + csvRows(1, 1001));
  expectPromise({"compare", full.string(), full.string()}, work, 0);
  // 2 rows of the other's 1000 is not a pass on the 2 they share.
  expectPromise({"compare", full.string(), two.string()}, work, 2, "998 step(s) only in");
  expectPromise({"compare", two.string(), full.string()}, work, 2, "only in");
  expectPromise({"compare", full.string(), shifted.string()}, work, 2, "only in");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"header_only", csvHeader()},
      {"no_header", csvRows(0, 3)},
      {"bad_number", csvHeader() + "0,0,0,1e400,0,0,0,0,0,0,0,0,0,0,0,0,0\n"},
      {"short_row", csvHeader() + "0,0,0\n"},
      {"binary", std::string("\x00\x01\x02\xff", 4) + csvHeader()},
  };
  for (const auto& [name, text] : bad) {
    SCOPED_TRACE(name);
    const fs::path file = work / (name + ".csv");
    writeBytes(file, text);
    expectPromise({"compare", full.string(), file.string()}, work, 2, name + ".csv");
  }
  expectPromise({"compare", full.string(), full.string(), "--tol", "inf"}, work, 2, "--tol");
  expectPromise({"compare", full.string(), full.string(), "--tol", "nan"}, work, 2, "--tol");
}

// ---- command-line values ----------------------------------------------------------------

TEST(HostileInput, OptionValuesAreRangeChecked) {
  const fs::path work = scratch("options");
  const std::string csv = (work / "t.csv").string();
  const std::string fast = (work / "fast.toml").string();
  writeBytes(fast, robotWith("rate_hz = 1000", "rate_hz = 20000"));
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::vector<Case> cases = {
      {{"simulate", kSpec, "--gains", kPaperGains, "--csv", csv, "--seconds", "inf"}, "--seconds"},
      {{"simulate", kSpec, "--gains", kPaperGains, "--csv", csv, "--seconds", "1e300"}, "--seconds"},
      {{"simulate", kSpec, "--gains", kPaperGains, "--csv", csv, "--seconds", "-1"}, "--seconds"},
      {{"simulate", kSpec, "--gains", kPaperGains, "--csv", csv, "--seconds", "nan"}, "--seconds"},
      {{"simulate", kSpec, "--gains", kPaperGains, "--csv", csv, "--seconds", "1e5"}, "--seconds"},
      // Within the seconds limit, but an hour at 20 kHz is more steps than a run may hold.
      {{"simulate", fast, "--gains", kPaperGains, "--csv", csv, "--seconds", "3600"}, "steps at the spec's rate 20000 Hz"},
      {{"hil", fast, "--gains", kPaperGains, "--simavr", kElf, "--seconds", "3600"}, "steps at the spec's rate 20000 Hz"},
      {{"simulate", kSpec, "--gains", kPaperGains, "--csv", csv, "--hil", "--replay", (work / "none.csv").string()},
       "none.csv: cannot read"},
      {{"simavr", kElf, "--seconds", "inf", "--csv", csv}, "--seconds"},
      {{"simavr", kElf, "--seconds", "1e9", "--csv", csv}, "--seconds"},
      {{"simavr", kElf, "--seconds", "nan", "--csv", csv}, "--seconds"},
      {{"simavr", kElf, "--seconds", "1e9", "--pty"}, "--seconds"},
      {{"simavr", kElf, "--seconds", "1", "--pins-interval", "1e-12", "--pins-csv", csv}, "--pins-interval"},
      {{"simavr", kElf, "--seconds", "1", "--pins-interval", "nan", "--pins-csv", csv}, "--pins-interval"},
      {{"simavr", kElf, "--seconds", "0.1", "--rate", "1e300", "--csv", csv}, "--rate"},
      {{"simavr", kElf, "--seconds", "0.1", "--rate", "inf", "--csv", csv}, "--rate"},
      {{"simavr", kElf, "--seconds", "0.1", "--rc-r", "inf", "--csv", csv}, "--rc-r"},
      {{"simavr", kElf, "--seconds", "0.1", "--send", "decimation=0", "--csv", csv}, "decimation"},
      {{"simavr", kElf, "--seconds", "0.1", "--send", "scenario=99999999999999999999", "--csv", csv}, "scenario"},
      {{"log", "--port", (work / "no-such-port").string(), "--seconds", "inf"}, "--seconds"},
      {{"log", "--port", (work / "no-such-port").string(), "--send", "decimation=0"}, "decimation"},
      {{"hil", kSpec, "--gains", kPaperGains, "--simavr", kElf, "--seconds", "inf"}, "--seconds"},
      {{"hil", kSpec, "--gains", kPaperGains, "--simavr", kElf, "--seconds", "1e9"}, "--seconds"},
      {{"demo", kSpec, "--audit", kPaperGains, "-o", (work / "demo").string(), "--elf", kElf, "--seconds", "inf"}, "--seconds"},
      {{"report", "-o", (work / "report").string(), "--seconds", "1e300"}, "--seconds"},
      {{"sweep", kSpec, "--param", "gamma", "--values", "1e300"}, "--values"},
      {{"sweep", kSpec, "--param", "gamma", "--values", "inf"}, "--values"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args[0] + " " + c.expect);
    expectPromise(c.args, work, 2, c.expect);
  }
}

// ---- firmware ELFs --------------------------------------------------------------------

std::vector<std::string> simavrArgs(const fs::path& elf, const fs::path& work) {
  return {"simavr", elf.string(), "--seconds", "0.02", "--firmware", kFirmwareFile, "--csv", (work / "t.csv").string()};
}

TEST(HostileInput, ForeignAndTruncatedElfsAreRefused) {
  const fs::path work = scratch("elf_foreign");
  const std::string image = readText(kElf);
  ASSERT_GT(image.size(), 4096u);
  // An x86-64 ELF: the firmware image marked ELFCLASS64, EM_X86_64. Not obsctl itself, whose
  // size depends on the build: the sanitizer build's is past the ELF size limit, which is
  // then what refuses it.
  std::string x86 = image;
  x86[4] = 2;      // EI_CLASS: ELFCLASS64
  x86[18] = 62;    // e_machine: EM_X86_64
  x86[19] = 0;
  writeBytes(work / "x86_64.elf", x86);
  expectPromise(simavrArgs(work / "x86_64.elf", work), work, 2, "not a 32-bit ELF");
  for (const std::size_t length : {std::size_t{0}, std::size_t{3}, std::size_t{40}, std::size_t{52}, std::size_t{500},
                                   image.size() / 2, image.size() - 1}) {
    SCOPED_TRACE(length);
    const fs::path cut = work / "cut.elf";
    writeBytes(cut, image.substr(0, length));
    expectPromise(simavrArgs(cut, work), work, 2, "cut.elf");
    fs::remove(cut);
  }
  std::string arm = image;
  arm[18] = 40;  // e_machine EM_ARM
  writeBytes(work / "arm.elf", arm);
  expectPromise(simavrArgs(work / "arm.elf", work), work, 2, "e_machine 40");
  writeBytes(work / "random.elf", "\x7f" "ELF" + std::string(4000, '\xa5'));
  expectPromise(simavrArgs(work / "random.elf", work), work, 2, "random.elf");
}

// What libsimavr's reader walks: the ELF header, the section table, the name and symbol
// tables and .mmcu. Random bytes of those flipped, in a fixed sequence: each copy either
// still runs (exit 0) or is refused (exit 2); none crashes obsctl or hangs it (without
// the check, some of them crash libsimavr's reader with SIGSEGV).
// A field of the firmware's ELF32 image (little-endian, as the AVR and this host are).
template <typename T>
T littleEndian(const std::string& image, std::size_t at) {
  T v = 0;
  std::memcpy(&v, image.data() + at, sizeof v);
  return v;
}

TEST(HostileInput, DamagedElfHeadersAndTablesNeverCrash) {
  const fs::path work = scratch("elf_flips");
  const std::string image = readText(kElf);
  ASSERT_GT(image.size(), 4096u);
  // Regions from the image's own tables (ELF32, little-endian: checked above by the run).
  const auto u32 = [&](std::size_t at) { return littleEndian<std::uint32_t>(image, at); };
  const auto u16 = [&](std::size_t at) { return littleEndian<std::uint16_t>(image, at); };
  const std::uint32_t shoff = u32(32);
  const std::uint16_t shnum = u16(48), shstrndx = u16(50);
  std::vector<std::pair<std::size_t, std::size_t>> regions{{0, 52}, {shoff, std::size_t{shnum} * 40}};
  const std::size_t names = u32(shoff + shstrndx * 40u + 16);
  for (std::uint16_t i = 0; i < shnum; ++i) {
    const std::size_t sh = shoff + i * 40u;
    const std::uint32_t type = u32(sh + 4), offset = u32(sh + 16), size = u32(sh + 20);
    const std::string name(image.c_str() + names + u32(sh));
    if (type == 2 /* SYMTAB */ || type == 3 /* STRTAB */ || name == ".mmcu")
      regions.emplace_back(offset, std::min<std::size_t>(size, 4096));
  }
  std::mt19937 rng(20261221);
  int ran = 0, refused = 0;
  for (int k = 0; k < 120; ++k) {
    std::string copy = image;
    const auto& [begin, size] = regions[static_cast<std::size_t>(k) % regions.size()];
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f)
      copy[begin + rng() % size] ^= static_cast<char>(1u << (rng() % 8));
    const fs::path elf = work / "flipped.elf";
    writeBytes(elf, copy);
    const std::vector<std::string> args = simavrArgs(elf, work);
    const std::set<std::string> before = entries(work);
    const Outcome r = obsctl(args, work);
    SCOPED_TRACE("mutation " + std::to_string(k));
    EXPECT_FALSE(r.timedOut) << show(args, r);
    ASSERT_EQ(r.signal, 0) << show(args, r);
    ASSERT_TRUE(r.code == 0 || r.code == 2) << show(args, r);
    if (r.code == 2) {
      ++refused;
      EXPECT_EQ(lines(r.err), 1u) << show(args, r);
      EXPECT_EQ(entries(work), before) << show(args, r);
    } else {
      ++ran;
      fs::remove(work / "t.csv");
    }
    fs::remove(elf);
  }
  std::printf("damaged ELF tables: %d ran, %d refused\n", ran, refused);
  EXPECT_GT(refused, 0);
}

// The file range [offset, offset + size) of the section called `name` (ELF32,
// little-endian, as the firmware's is), or {0, 0}.
std::pair<std::size_t, std::size_t> sectionRange(const std::string& image, const std::string& name) {
  const auto u32 = [&](std::size_t at) { return littleEndian<std::uint32_t>(image, at); };
  const auto u16 = [&](std::size_t at) { return littleEndian<std::uint16_t>(image, at); };
  const std::uint32_t shoff = u32(32);
  const std::uint16_t shnum = u16(48), shstrndx = u16(50);
  const std::size_t names = u32(shoff + shstrndx * 40u + 16);
  for (std::uint16_t i = 0; i < shnum; ++i) {
    const std::size_t sh = shoff + i * 40u;
    if (image.c_str() + names + u32(sh) == name) return {u32(sh + 16), u32(sh + 20)};
  }
  return {0, 0};
}

// The program itself damaged: 4 bits flipped at random in .text and .data, copy after
// copy in a fixed sequence. The tables stay sound, so each copy loads and runs, and what
// it does is anyone's guess: it may still work (exit 0), stop answering (refused: exit 2,
// one line, nothing left behind), or crash, refuse a command it should take, garble its
// frames or overrun, which is the run's verdict (exit 1, each line saying which). It must never take obsctl down with
// it: before the simulator guarded simavr's flash, about 1 copy in 400 did (an ELPM
// reading 16 MiB past it, SIGSEGV); tests/firmware's Harness tests hold that class
// exactly, this one whatever else a damaged program finds.
TEST(HostileInput, DamagedCodeNeverCrashesObsctl) {
  const fs::path work = scratch("code_flips");
  const std::string image = readText(kElf);
  const std::pair<std::size_t, std::size_t> sections[] = {sectionRange(image, ".text"), sectionRange(image, ".data")};
  std::size_t total = 0;
  for (const auto& [offset, size] : sections) {
    ASSERT_GT(size, 0u);
    ASSERT_LE(offset + size, image.size());
    total += size;
  }
  std::mt19937 rng(1);
  int ran = 0, verdicts = 0, refused = 0;
  for (int k = 0; k < 160; ++k) {
    std::string copy = image;
    for (int f = 0; f < 4; ++f) {
      std::size_t at = rng() % total;
      for (const auto& [offset, size] : sections) {
        if (at < size) {
          copy[offset + at] ^= static_cast<char>(1u << (rng() % 8));
          break;
        }
        at -= size;
      }
    }
    const fs::path elf = work / "damaged.elf";
    writeBytes(elf, copy);
    const std::vector<std::string> args = simavrArgs(elf, work);
    const std::set<std::string> before = entries(work);
    const Outcome r = obsctl(args, work);
    SCOPED_TRACE("copy " + std::to_string(k));
    ASSERT_FALSE(r.timedOut) << show(args, r);
    ASSERT_EQ(r.signal, 0) << show(args, r);
    ASSERT_TRUE(r.code == 0 || r.code == 1 || r.code == 2) << show(args, r);
    if (r.code == 2) {
      ++refused;
      EXPECT_EQ(lines(r.err), 1u) << show(args, r);
      EXPECT_EQ(r.err.rfind("obsctl", 0), 0u) << show(args, r);
      EXPECT_EQ(entries(work), before) << show(args, r);
    } else if (r.code == 1) {
      ++verdicts;
      std::istringstream err(r.err);
      for (std::string line; std::getline(err, line);)
        EXPECT_TRUE(line.find("the firmware stopped") != std::string::npos ||
                    line.find("the firmware refused") != std::string::npos ||
                    line.find("corrupt frame") != std::string::npos || line.find("overrun") != std::string::npos)
            << line << "\n" << show(args, r);
    } else {
      ++ran;
    }
    fs::remove(work / "t.csv");
    fs::remove(elf);
  }
  std::printf("damaged code: %d ran, %d ended in a run verdict, %d refused\n", ran, verdicts, refused);
  EXPECT_GT(ran, 0);
  EXPECT_GT(refused, 0);
}

// firmware.json beside an ELF (or --firmware) is read for the rate and the PWM channels:
// a damaged or foreign one is bad input too.
TEST(HostileInput, DamagedFirmwareFilesAreRefused) {
  const fs::path work = scratch("firmware-files");
  const std::string text = readText(kFirmwareFile);
  ASSERT_NE(text.find("\"rate_hz\": 1000.0"), std::string::npos);
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string h = text;
    const auto at = h.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? h : h.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::pair<std::string, std::string>>> cases = {
      {"rate_overflow", {with("\"rate_hz\": 1000.0", "\"rate_hz\": 99999999999999999999999"), "rate_hz: must be finite"}},
      {"rate_zero", {with("\"rate_hz\": 1000.0", "\"rate_hz\": 0"), "rate_hz: must be in 1..20000 Hz"}},
      {"rate_huge", {with("\"rate_hz\": 1000.0", "\"rate_hz\": 4000000000"), "rate_hz"}},
      {"rate_text", {with("\"rate_hz\": 1000.0", "\"rate_hz\": \"fast\""), "rate_hz: must be a number"}},
      {"pwm_overflow", {with("\"at_duty_0\": -1.0", "\"at_duty_0\": -1e999"), "malformed JSON: [json.exception.out_of_range.406] number overflow"}},
      {"pwm_huge", {with("\"at_duty_0\": -1.0", "\"at_duty_0\": -1e300"), "pwm[1].at_duty_0: must be finite and at most 1e9"}},
      {"dims_huge", {with("\"n\": 4", "\"n\": 99999999999"), "dimensions.n: must be in 1..255"}},
      {"signals_short", {with("\"signals\": [", "\"signals\": [], \"was\": ["), "signals: must have 11 entries"}},
      {"deep", {std::string(100000, '[') + std::string(100000, ']'), "format: missing"}},
      {"too_large", {text + std::string(2u << 20, ' '), "larger than the limit"}},
      {"not_json", {"int main(void) { return 0; }\n", "malformed JSON"}},
      {"foreign", {"{\"K\": [[1.0]]}\n", "format: missing"}},
  };
  for (const auto& [name, c] : cases) {
    SCOPED_TRACE(name);
    const fs::path h = work / (name + ".json");
    writeBytes(h, c.first);
    expectPromise({"simavr", kElf, "--seconds", "0.02", "--firmware", h.string(), "--csv", (work / "t.csv").string()}, work, 2,
                  c.second);
  }
  expectPromise({"simavr", kElf, "--seconds", "0.02", "--firmware", "/dev/zero"}, work, 2, "larger than the limit");
}

// ---- the firmware's answers ------------------------------------------------------------

TEST(HostileInput, RefusedCommandsAreNotSuccess) {
  const fs::path work = scratch("nak");
  // The host sends scenario numbers the firmware may know; its NAK is the answer.
  const Outcome r = expectPromise({"simavr", kElf, "--seconds", "0.2", "--send", "scenario=99", "--csv", (work / "t.csv").string()},
                              work, 2, "refused 'scenario=99'");
  EXPECT_NE(r.out.find("NAK BAD_ARGUMENT"), std::string::npos) << r.out;
}

// Ctrl-C in an unpaced run keeps what was logged: the CSV is written from the rows so far.
TEST(HostileInput, InterruptedSimavrRunKeepsItsRows) {
  const fs::path work = scratch("sigint");
  const fs::path csv = work / "t.csv";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int out = ::open((work / "out.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(out, STDOUT_FILENO);
    ::dup2(out, STDERR_FILENO);
    ::execl(OBSCTL_EXE, OBSCTL_EXE, "simavr", kElf.c_str(), "--seconds", "3600", "--csv", csv.c_str(), nullptr);
    ::_exit(127);
  }
  // Signal once the run streams (START acknowledged) and has had a moment to log rows.
  for (int i = 0; i < 6000 && readText(work / "out.txt").find("start -> ACK") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const std::string log = readText(work / "out.txt");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << log;
  EXPECT_NE(log.find("SIGINT: stopped at t="), std::string::npos) << log;
  ASSERT_TRUE(fs::exists(csv)) << log;
  const std::string rows = readText(csv);
  EXPECT_GT(lines(rows), 2u) << log;
}

}  // namespace
