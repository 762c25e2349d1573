// The firmware build's flash and static-RAM rule on the real firmware ELF and the Uno's
// optiboot: the use as the HEX and the section table give it, a fit, and limits one byte
// short of the use refused.
#include <gtest/gtest.h>

#include <string>

#include "board/intel_hex.hpp"
#include "budget/memory_budget.hpp"
#include "../run_command.hpp"
#include "spec/input_error.hpp"

namespace obsctl::budget {
namespace {

const std::string kElf = OBSCTL_FIRMWARE_ELF;
const std::string kOptibootHex = OBSCTL_OPTIBOOT_HEX;

std::string withExtension(const std::string& path, const std::string& ext) {
  return path.substr(0, path.rfind('.')) + ext;
}

TEST(MemoryBudget, FlashIsWhatTheHexProgrammes) {
  // The HEX holds .text and .data (Makefile.avr's objcopy), the bytes the chip is given.
  const MemoryUse use = readMemoryUse(kElf);
  EXPECT_EQ(use.flashBytes, board::readIntelHex(withExtension(kElf, ".hex")).size());
  EXPECT_GT(use.staticRamBytes, 0u);
  EXPECT_EQ(readMemoryUse(withExtension(kOptibootHex, ".elf")).flashBytes, board::readIntelHex(kOptibootHex).size());
}

TEST(MemoryBudget, AnImageWithinBothLimitsFitsAndOneByteOverEitherDoesNot) {
  const MemoryUse use = readMemoryUse(kElf);
  MemoryLimits limits{"duemilanove", use.flashBytes, use.staticRamBytes};
  EXPECT_TRUE(fits(use, limits));
  EXPECT_EQ(memoryRefusal(kElf, use, limits), "");
  limits.flashBytes -= 1;
  EXPECT_FALSE(fits(use, limits));
  EXPECT_EQ(memoryRefusal(kElf, use, limits), "error: " + kElf + ": flash " + std::to_string(use.flashBytes) +
                                                  " bytes, over the " + std::to_string(use.flashBytes - 1) +
                                                  " of duemilanove");
  limits.flashBytes += 1;
  *limits.staticRamBytes -= 1;
  EXPECT_FALSE(fits(use, limits));
  EXPECT_NE(memoryRefusal(kElf, use, limits).find(": static RAM " + std::to_string(use.staticRamBytes) + " bytes"),
            std::string::npos);
  limits.staticRamBytes.reset();  // a bootloader's RAM is not judged
  EXPECT_TRUE(fits(use, limits));
}

TEST(MemoryBudget, TheCommandPrintsTheUseOrRefusesInOneLine) {
  const MemoryUse use = readMemoryUse(kElf);
  const std::string flash = std::to_string(use.flashBytes), ram = std::to_string(use.staticRamBytes);
  const test::Outcome fit = test::obsctlExe("memory-budget " + kElf + " --board duemilanove --flash-bytes 30720 --ram-bytes 1536");
  EXPECT_EQ(fit.code, 0) << fit.output;
  EXPECT_EQ(fit.output.rfind(kElf + " on duemilanove: flash " + flash + " / 30720 bytes (", 0), 0u) << fit.output;
  EXPECT_NE(fit.output.find(", static RAM " + ram + " / 1536 bytes ("), std::string::npos) << fit.output;

  const test::Outcome over = test::obsctlExe("memory-budget " + kElf + " --board duemilanove --flash-bytes " +
                                             std::to_string(use.flashBytes - 1) + " --ram-bytes 1536");
  EXPECT_EQ(over.code, 3);
  EXPECT_EQ(over.output, "error: " + kElf + ": flash " + flash + " bytes, over the " +
                             std::to_string(use.flashBytes - 1) + " of duemilanove\n");

  const test::Outcome boot = test::obsctlExe("memory-budget " + withExtension(kOptibootHex, ".elf") + " --board uno --boot-section");
  EXPECT_EQ(boot.code, 0) << boot.output;
  EXPECT_NE(boot.output.find(" on uno's boot section: flash "), std::string::npos) << boot.output;
  EXPECT_NE(boot.output.find(" / 512 bytes ("), std::string::npos) << boot.output;
  // The firmware does not fit a 512-byte boot section.
  EXPECT_EQ(test::obsctlExe("memory-budget " + kElf + " --board uno --boot-section").code, 3);
}

TEST(MemoryBudget, ANonElfOrAMissingLimitIsBadInput) {
  EXPECT_THROW(readMemoryUse(OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml"), InputError);
  EXPECT_EQ(test::obsctlExe(std::string("memory-budget ") + OBSCTL_SOURCE_DIR "/specs/flexible_joint.toml --board uno "
                                                                              "--flash-bytes 1 --ram-bytes 1")
                .code,
            2);
  EXPECT_EQ(test::obsctlExe("memory-budget " + kElf + " --board duemilanove --flash-bytes 30720").code, 2);
  EXPECT_EQ(test::obsctlExe("memory-budget " + kElf + " --board mega --boot-section").code, 2);
}

}  // namespace
}  // namespace obsctl::budget
