// The boards obsctl board emulates: the chip, its clock, where the boot section starts (the
// BOOTSZ fuses the board ships with; the core starts there, as BOOTRST makes it) and the
// bootloader Debian's arduino-core-avr installs for it (the Uno's does not fit: Makefile.avr's
// optiboot target builds one that does). Their firmware-side facts are in
// boards/NAME.h.
#pragma once

#include <cstdint>
#include <string>

namespace obsctl::board {

struct BoardProfile {
  std::string name;
  std::string mcu;              // simavr's name
  std::uint32_t frequencyHz = 0;
  std::uint32_t flashBytes = 0;
  std::uint32_t bootStart = 0;  // byte address; the boot section runs to the end of the flash
  std::string bootloader;       // default bootloader HEX
  std::string whenItDoesNotFit; // what to do instead, said when the bootloader is refused

  std::uint32_t bootSectionBytes() const { return flashBytes - bootStart; }
};

// "duemilanove" or "uno"; throws InputError for any other.
const BoardProfile& boardProfile(const std::string& name);

}  // namespace obsctl::board
