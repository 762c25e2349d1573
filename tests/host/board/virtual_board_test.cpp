// The flash-and-boot path as a user runs it, on obsctl board --pty: the Duemilanove's own
// bootloader (Debian's arduino-core-avr) in simavr, the real avrdude through
// `make -f Makefile.avr flash PORT=<pty>`, then obsctl log and obsctl hil on the same pty,
// each open resetting the board. Nothing asserts wall-clock time: avrdude and the logger
// keep their own time-outs, and every child is bounded by one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "../child_process.hpp"
#include "../run_command.hpp"
#include "board/board_profile.hpp"
#include "board/intel_hex.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using obsctl::test::ChildProcess;
using obsctl::test::Outcome;
using obsctl::test::runCommand;

const fs::path kFirmwareDir = fs::path(OBSCTL_FIRMWARE_ELF).parent_path();
const fs::path kHilDir = fs::path(OBSCTL_FIRMWARE_HIL_ELF).parent_path();
const std::string kHex = (kFirmwareDir / "obsctl_fw.hex").string();
const std::string kHilHex = (kHilDir / "obsctl_fw_hil.hex").string();
// The firmware.json of the firmware flashed: obsctl log converts its samples with its formats.
const std::string kFirmware = (kFirmwareDir / "gen" / "firmware.json").string();

fs::path tempDir(const std::string& name) { return obsctl::test::scratchDir("obsctl_virtual_board_test", name); }

std::string readBinary(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// obsctl board --pty until the guard goes (SIGTERM: it saves the flash file and exits 0).
class Board {
 public:
  explicit Board(const std::string& flashFile, const std::vector<std::string>& extra = {})
      : child_(argv(flashFile, extra)) {
    if (auto line = child_.readLine(20s); line && line->rfind("pty: ", 0) == 0) path_ = line->substr(5);
  }
  const std::string& path() const { return path_; }
  // Stops it and returns everything it printed; its exit code in `code`.
  std::string stop(int& code) {
    code = child_.stop(SIGTERM);
    return child_.output();
  }

 private:
  static std::vector<std::string> argv(const std::string& flashFile, const std::vector<std::string>& extra) {
    std::vector<std::string> a{OBSCTL_EXE, "board", "--pty", "--flash-file", flashFile};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  ChildProcess child_;
  std::string path_;
};

// make -f Makefile.avr flash, as the README shows it, against the build the tests use.
Outcome makeFlash(const std::string& port, bool hil = false) {
  const std::string dir = hil ? kHilDir.string() : kFirmwareDir.string();
  const std::string spec = hil ? OBSCTL_FIRMWARE_HIL_SPEC : OBSCTL_FIRMWARE_SPEC;
  return runCommand(std::string("make --no-print-directory -C " OBSCTL_SOURCE_DIR " -f Makefile.avr flash") +
                    (hil ? " HIL=1" : "") + " OBSCTL=" OBSCTL_EXE " BUILD_DIR=" + dir + " SPEC=" + spec +
                    " BOARD=" OBSCTL_FIRMWARE_BOARD " FLASH_TIMEOUT=45 PORT=" + port + " 2>&1");
}

// avrdude by itself (verify only, or another rate), bounded as the Makefile bounds it.
Outcome avrdude(const std::string& port, const std::string& args, int baud = 57600) {
  return runCommand("timeout 45 avrdude -c arduino -p m328p -P " + port + " -b " + std::to_string(baud) + " " + args +
                    " 2>&1");
}

// The HEX as the bytes avr-objcopy makes of it, from address 0.
std::string hexBytes(const std::string& hex, const fs::path& dir) {
  const fs::path bin = dir / (fs::path(hex).stem().string() + ".bin");
  const Outcome r = runCommand("avr-objcopy -I ihex -O binary " + hex + " " + bin.string() + " 2>&1");
  EXPECT_EQ(r.code, 0) << r.output;
  return readBinary(bin);
}

long count(const std::string& out, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(pattern))) return -1;
  return std::stol(m[1]);
}

const std::regex kCleanLog(R"(log: (\d+) frames \((\d+) samples\), 0 corrupt, 0 seq gaps, 0 overruns, 0 drops in )");

TEST(VirtualBoard, MakeFlashWritesAndVerifiesAndTheFlashEqualsTheHexByteForByte) {
  ASSERT_TRUE(fs::exists(kHex)) << kHex;
  const fs::path dir = tempDir("flash");
  const fs::path flashFile = dir / "flash.bin";
  Board board(flashFile.string());
  ASSERT_FALSE(board.path().empty());
  const Outcome f = makeFlash(board.path());
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_TRUE(std::regex_search(f.output, std::regex(R"(\d+ bytes of flash verified)"))) << f.output;
  int code = -1;
  const std::string out = board.stop(code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_GE(count(out, R"(, (\d+) resets)"), 1) << out;

  const std::string flash = readBinary(flashFile);
  ASSERT_EQ(flash.size(), 32768u);
  const std::string app = hexBytes(kHex, dir);
  ASSERT_GT(app.size(), 1000u);
  EXPECT_EQ(flash.substr(0, app.size()), app) << "the board's flash differs from " << kHex;
  // Erased beyond the application (avrdude -D: no chip erase, the bootloader erases pages
  // as it writes them), and the boot section still the bootloader.
  EXPECT_EQ(flash.find_first_not_of('\xFF', app.size()), 0x7800u);
  const auto& due = obsctl::board::boardProfile("duemilanove");
  for (const auto& [address, value] : obsctl::board::readIntelHex(due.bootloader))
    ASSERT_EQ(static_cast<std::uint8_t>(flash[address]), value) << address;
}

TEST(VirtualBoard, AVerifyAgainstAHexWithOneByteChangedFails) {
  ASSERT_TRUE(fs::exists(kHex)) << kHex;
  const fs::path dir = tempDir("verify");
  Board board((dir / "flash.bin").string());
  ASSERT_FALSE(board.path().empty());
  const Outcome f = makeFlash(board.path());
  ASSERT_EQ(f.code, 0) << f.output;

  // One byte in the middle of the image changed, back to HEX by avr-objcopy.
  std::string bytes = hexBytes(kHex, dir);
  const std::size_t at = bytes.size() / 2;
  bytes[at] = static_cast<char>(bytes[at] ^ 0x01);
  const fs::path changedBin = dir / "changed.bin", changedHex = dir / "changed.hex";
  std::ofstream(changedBin, std::ios::binary) << bytes;
  const Outcome c = runCommand("avr-objcopy -I binary -O ihex " + changedBin.string() + " " + changedHex.string() + " 2>&1");
  ASSERT_EQ(c.code, 0) << c.output;

  const Outcome bad = avrdude(board.path(), "-U flash:v:" + changedHex.string() + ":i");
  EXPECT_NE(bad.code, 0) << bad.output;
  EXPECT_NE(bad.code, 124) << "avrdude timed out instead of failing: " << bad.output;
  char where[32];
  std::snprintf(where, sizeof where, "0x%04zx", at);
  EXPECT_NE(bad.output.find(where), std::string::npos) << "the mismatch is not reported at " << where << ":\n"
                                                       << bad.output;
  // The same verify against the HEX itself passes: the one byte is what failed it.
  const Outcome good = avrdude(board.path(), "-U flash:v:" + kHex + ":i");
  EXPECT_EQ(good.code, 0) << good.output;
}

TEST(VirtualBoard, AWrongBaudFailsAsOnARealBoard) {
  const fs::path dir = tempDir("baud");
  Board board((dir / "flash.bin").string());
  ASSERT_FALSE(board.path().empty());
  // Two sync attempts, not avrdude's ten: each waits out its own time-out (about 5 s).
  const Outcome r = avrdude(board.path(), "-x attempts=2 -U flash:w:" + kHex + ":i", 115200);
  EXPECT_NE(r.code, 0) << r.output;
  EXPECT_NE(r.code, 124) << "avrdude timed out instead of failing: " << r.output;
  EXPECT_NE(r.output.find("not in sync"), std::string::npos) << r.output;
  int code = -1;
  const std::string out = board.stop(code);
  EXPECT_EQ(code, 0) << out;
  EXPECT_GT(count(out, R"((\d+) bytes dropped for a mismatched rate)"), 0) << out;
  EXPECT_NE(out.find("port at 115200 baud, UART0 at 58824 (+95.8 %): bytes dropped"), std::string::npos) << out;
  // Nothing was written.
  const std::string flash = readBinary(dir / "flash.bin");
  ASSERT_EQ(flash.size(), 32768u);
  EXPECT_EQ(flash.find_first_not_of('\xFF'), 0x7800u);
}

TEST(VirtualBoard, LogAfterFlashingIsCleanAndAgainAfterASecondReset) {
  ASSERT_TRUE(fs::exists(kHex)) << kHex;
  const fs::path dir = tempDir("log");
  Board board((dir / "flash.bin").string());
  ASSERT_FALSE(board.path().empty());
  const Outcome f = makeFlash(board.path());
  ASSERT_EQ(f.code, 0) << f.output;
  for (int session = 1; session <= 2; ++session) {
    const std::string csv = (dir / ("log" + std::to_string(session) + ".csv")).string();
    // Each open resets the board: the bootloader listens first, then the firmware boots
    // stopped; the PINGs are repeated until it answers (--timeout).
    const Outcome r = runCommand(std::string("timeout 30 " OBSCTL_EXE " log --port ") + board.path() +
                                 " --firmware " + kFirmware + " --seconds 3 --timeout 5 --csv " + csv + " 2>&1");
    ASSERT_EQ(r.code, 0) << "session " << session << ":\n" << r.output;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, kCleanLog)) << r.output;
    EXPECT_GT(std::stol(m[2]), 100) << r.output;  // samples: 3 s at the firmware's decimation
    EXPECT_NE(r.output.find("ping -> PING_REPLY"), std::string::npos) << r.output;
  }
  int code = -1;
  const std::string out = board.stop(code);
  EXPECT_EQ(code, 0) << out;
  // avrdude's open, then one per obsctl log; after each log's open the bootloader ran
  // (UART0 at its 57,600 baud setting) before the firmware set 1 Mbaud: the firmware
  // started from the bootloader, not from a cold reset.
  EXPECT_GE(count(out, R"(, (\d+) resets)"), 3) << out;
  const auto occurrences = [&](const std::string& what) {
    long n = 0;
    for (std::size_t at = out.find(what); at != std::string::npos; at = out.find(what, at + 1)) ++n;
    return n;
  };
  // (Right at a reset UBRR0 is 0, which is 1 Mbaud too: a "bytes pass" may be printed before
  // the bootloader sets its rate, with the receiver still off. Hence the order, not counts.)
  EXPECT_EQ(occurrences("port at 1000000 baud, UART0 at 58824 (+1600.0 %): bytes dropped"), 2) << out;
  std::size_t at = out.find("port opened: reset");
  at = out.find("port opened: reset", at + 1);  // the first log's open (avrdude's was first)
  for (int session = 1; session <= 2; ++session) {
    ASSERT_NE(at, std::string::npos) << session << ":\n" << out;
    const std::size_t boot = out.find("UART0 at 58824 (+1600.0 %): bytes dropped", at);
    ASSERT_NE(boot, std::string::npos) << session << ":\n" << out;
    EXPECT_NE(out.find("UART0 at 1000000 (+0.0 %): bytes pass", boot), std::string::npos) << session << ":\n" << out;
    at = out.find("port opened: reset", at + 1);
  }
}

TEST(VirtualBoard, HilOverTheVirtualBoardFlashedTheSameWay) {
  ASSERT_TRUE(fs::exists(kHilHex)) << kHilHex;
  const fs::path dir = tempDir("hil");
  Board board((dir / "flash.bin").string());
  ASSERT_FALSE(board.path().empty());
  const Outcome f = makeFlash(board.path(), true);
  ASSERT_EQ(f.code, 0) << f.output;
  const std::string gains = (kHilDir / "gen" / "gains.json").string();
  const std::string csv = (dir / "hil.csv").string(), timing = (dir / "timing.csv").string();
  // --allow-missed: the real-time board can let a y miss its tick on a loaded machine;
  // the replay below holds the same ys, so the comparison does not depend on it.
  const Outcome r = runCommand(std::string("timeout 40 " OBSCTL_EXE " hil " OBSCTL_FIRMWARE_HIL_SPEC " --gains ") + gains +
                               " --port " + board.path() + " --seconds 3 --csv " + csv + " --timing-csv " + timing +
                               " --allow-missed 2>&1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(count(r.output, R"(lost HIL_U (\d+))"), 0) << r.output;
  EXPECT_EQ(count(r.output, R"(corrupt frames (\d+) from the chip)"), 0) << r.output;
  const std::string ref = (dir / "ref.csv").string();
  const Outcome s = runCommand(std::string(OBSCTL_EXE " simulate " OBSCTL_FIRMWARE_HIL_SPEC " --gains ") + gains +
                               " --hil --replay " + timing + " --seconds 3 --decimation 1 --csv " + ref + " 2>&1");
  ASSERT_EQ(s.code, 0) << s.output;
  const Outcome c = runCommand(std::string(OBSCTL_EXE " compare ") + ref + " " + csv + " --tol 1e-4 2>&1");
  EXPECT_EQ(c.code, 0) << c.output;
}

TEST(VirtualBoard, UnoWithAnOptibootThatFitsFlashesAndLogs) {
  ASSERT_TRUE(fs::exists(OBSCTL_OPTIBOOT_HEX)) << OBSCTL_OPTIBOOT_HEX << " (make -f Makefile.avr optiboot)";
  ASSERT_TRUE(fs::exists(kHex)) << kHex;
  const fs::path dir = tempDir("uno");
  Board board((dir / "flash.bin").string(), {"--board", "uno", "--bootloader", OBSCTL_OPTIBOOT_HEX});
  ASSERT_FALSE(board.path().empty());
  // The Uno's rate (boards/uno.h: optiboot at 115200). The HEX is the Duemilanove build's:
  // the two board headers differ only in what Makefile.avr checks (the flash limit, the
  // rate avrdude uses), none of it compiled into the firmware.
  const Outcome f = avrdude(board.path(), "-D -U flash:w:" + kHex + ":i", 115200);
  ASSERT_EQ(f.code, 0) << f.output;
  EXPECT_TRUE(std::regex_search(f.output, std::regex(R"(\d+ bytes of flash verified)"))) << f.output;
  const Outcome r = runCommand(std::string("timeout 30 " OBSCTL_EXE " log --port ") + board.path() +
                               " --firmware " + kFirmware + " --seconds 3 --timeout 5 2>&1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, kCleanLog)) << r.output;
  int code = -1;
  const std::string out = board.stop(code);
  EXPECT_EQ(code, 0) << out;
  // optiboot ran at its rate (16 MHz / 8 / (UBRR0 + 1) with U2X0: 117,647) before the firmware.
  EXPECT_NE(out.find("port at 1000000 baud, UART0 at 117647 (+750.0 %): bytes dropped"), std::string::npos) << out;
  const std::string flash = readBinary(dir / "flash.bin");
  const std::string app = hexBytes(kHex, dir);
  ASSERT_EQ(flash.size(), 32768u);
  EXPECT_EQ(flash.substr(0, app.size()), app);
}

TEST(VirtualBoard, ABootloaderThatDoesNotFitItsBootSectionIsRefused) {
  // Debian's optiboot for the Uno: its last 20 bytes lie past the end of the flash.
  const Outcome r = runCommand(std::string(OBSCTL_EXE " board --pty --board uno --seconds 1 2>&1"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("optiboot_atmega328.hex: does not fit uno's boot section 0x7E00-0x7FFF"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("pty: "), std::string::npos) << "a board was started: " << r.output;
}

}  // namespace

namespace {

TEST(VirtualBoard, BadInputIsRefusedWithOneLineAndExit2) {
  const fs::path dir = tempDir("bad");
  const auto refused = [](const std::string& args, const std::string& why) {
    const Outcome r = runCommand(std::string(OBSCTL_EXE " board ") + args + " 2>&1");
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << args << ": " << r.output;
    EXPECT_FALSE(std::regex_search(r.output, std::regex("(^|\n)pty: "))) << "a board was started: " << r.output;
  };
  refused("--seconds 1", "--pty: is required");
  refused("--pty --board leonardo", "--board: leonardo: unknown board (duemilanove or uno)");
  const fs::path shortFlash = dir / "short.bin";
  std::ofstream(shortFlash, std::ios::binary) << "0123456789";
  refused("--pty --flash-file " + shortFlash.string(), "is 10 bytes, not a duemilanove's 32768-byte flash");
  refused("--pty --bootloader " + (dir / "none.hex").string(), "none.hex: cannot open");
}

}  // namespace
