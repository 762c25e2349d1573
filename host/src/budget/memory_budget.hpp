// The firmware build's rule on flash and static RAM: what an AVR ELF takes of each, read
// from its section table, against the limits of the board it is for. avr-gcc's address
// space: flash below 0x800000, static RAM from 0x800000 to 0x810000 (EEPROM, fuses and
// simavr's .mmcu section lie above and take neither).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace obsctl::budget {

struct MemoryUse {
  // What is programmed into flash (the HEX's bytes): the code and constants, and .data's
  // initial values, which the startup code copies from flash into RAM.
  std::uint64_t flashBytes = 0;
  // .data, .bss and .noinit: the RAM taken before the stack grows into the rest.
  std::uint64_t staticRamBytes = 0;
};

// Throws InputError naming the file when it is not a readable 32-bit AVR ELF.
MemoryUse readMemoryUse(const std::string& elfPath);

struct MemoryLimits {
  std::string where;                 // "duemilanove", "uno's boot section": named in the lines
  std::uint64_t flashBytes = 0;
  std::optional<std::uint64_t> staticRamBytes;  // none: RAM is not judged (a bootloader's)
};

bool fits(const MemoryUse& use, const MemoryLimits& limits);

// "ELF on WHERE: flash F / L bytes (P%), static RAM R / M bytes (Q%)".
std::string memoryLine(const std::string& elfPath, const MemoryUse& use, const MemoryLimits& limits);
// The first limit the use is over, as "error: ..." with both figures; empty when it fits.
std::string memoryRefusal(const std::string& elfPath, const MemoryUse& use, const MemoryLimits& limits);

}  // namespace obsctl::budget
