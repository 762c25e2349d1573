// Intel HEX reading and the boot-section check, on small files written here and on the
// bootloaders Debian ships.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../run_command.hpp"
#include "board/board_profile.hpp"
#include "board/flash_image.hpp"
#include "board/intel_hex.hpp"
#include "spec/input_error.hpp"

namespace {

namespace fs = std::filesystem;
using obsctl::InputError;
using namespace obsctl::board;

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = obsctl::test::scratchDir("obsctl_board_test", name) / "x.hex";
  std::ofstream(p) << text;
  return p.string();
}

std::string errorOf(const std::string& path) {
  try {
    readIntelHex(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IntelHex, ReadsDataWithExtendedAddresses) {
  // 2 bytes at 0x0010, then 1 byte at 0x10000 + 0x0002 (linear) and at 0x20 * 16 + 1.
  const std::string p = write("ok", ":020010000C944E\n:020000040001F9\n:01000200AA53\n:020000020020DC\n:01000100BB43\n:00000001FF\n");
  const HexImage h = readIntelHex(p);
  ASSERT_EQ(h.size(), 4u);
  EXPECT_EQ(h.at(0x10), 0x0C);
  EXPECT_EQ(h.at(0x11), 0x94);
  EXPECT_EQ(h.at(0x10002), 0xAA);
  EXPECT_EQ(h.at(0x201), 0xBB);
}

TEST(IntelHex, RefusesABadChecksumNamingTheLine) {
  EXPECT_NE(errorOf(write("sum3", ":020010000C944F\n:00000001FF\n")).find("line 1: checksum mismatch"), std::string::npos);
  EXPECT_NE(errorOf(write("trunc", ":020010000C944E\n")).find("no end-of-file record"), std::string::npos);
  EXPECT_NE(errorOf(write("len", ":030010000C944E\n:00000001FF\n")).find("line 1: byte count"), std::string::npos);
  EXPECT_NE(errorOf(write("junk", "hello\n")).find("line 1: not an Intel HEX record"), std::string::npos);
}

TEST(BootSection, TheDuemilanovesBootloaderFitsAndDebiansOptibootDoesNotFitTheUno) {
  const BoardProfile& due = boardProfile("duemilanove");
  const BoardProfile& uno = boardProfile("uno");
  ASSERT_TRUE(fs::exists(due.bootloader)) << due.bootloader << " (Debian's arduino-core-avr)";
  const HexImage ateMegaBoot = readIntelHex(due.bootloader);
  EXPECT_GE(ateMegaBoot.begin()->first, 0x7800u);
  EXPECT_NO_THROW(checkFitsBootSection(due, ateMegaBoot, due.bootloader));

  ASSERT_TRUE(fs::exists(uno.bootloader)) << uno.bootloader;
  const HexImage optiboot = readIntelHex(uno.bootloader);
  try {
    checkFitsBootSection(uno, optiboot, uno.bootloader);
    FAIL() << "Debian's optiboot was accepted for the Uno";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("does not fit uno's boot section 0x7E00-0x7FFF (512 bytes): it spans 0x7E00-0x8013, 20 of its"),
              std::string::npos)
        << m;
  }
  // The same image at the Duemilanove's larger section still runs past the flash's end.
  EXPECT_THROW(checkFitsBootSection(due, optiboot, uno.bootloader), InputError);
}

TEST(BootSection, TheFlashHoldsTheBootloaderAtTheBootSectionAndIsErasedElsewhere) {
  const BoardProfile& due = boardProfile("duemilanove");
  const auto image = boardFlash(due, due.bootloader, "");
  ASSERT_EQ(image.bytes.size(), 32768u);
  EXPECT_EQ(image.resetAddress, 0x7800u);
  for (std::size_t a = 0; a < 0x7800; ++a) ASSERT_EQ(image.bytes[a], 0xFF) << a;
  for (const auto& [address, value] : readIntelHex(due.bootloader)) ASSERT_EQ(image.bytes[address], value) << address;
  // A kept flash file of the wrong size is refused, not half-used.
  const std::string wrong = write("flash", "short");
  EXPECT_THROW(boardFlash(due, due.bootloader, wrong), InputError);
}

}  // namespace
