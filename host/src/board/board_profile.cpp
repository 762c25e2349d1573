#include "board/board_profile.hpp"

#include "spec/input_error.hpp"

namespace obsctl::board {

namespace {

const std::string kBootloaders = "/usr/share/arduino/hardware/arduino/avr/bootloaders/";

// Duemilanove: BOOTSZ = 00, a 2 KiB boot section (1024 words) at 0x7800, for ATmegaBOOT
// (the Arduino IDE's boards.txt: high fuse 0xDA). Uno: BOOTSZ = 11, 512 bytes at 0x7E00,
// for optiboot (high fuse 0xDE).
const BoardProfile kBoards[] = {
    {"duemilanove", "atmega328p", 16000000, 32768, 0x7800, kBootloaders + "atmega/ATmegaBOOT_168_atmega328.hex", ""},
    {"uno", "atmega328p", 16000000, 32768, 0x7E00, kBootloaders + "optiboot/optiboot_atmega328.hex",
     "build one that fits from Debian's source with `make -f Makefile.avr optiboot` and pass "
     "--bootloader BUILD_DIR/optiboot_atmega328.hex"},
};

}  // namespace

const BoardProfile& boardProfile(const std::string& name) {
  for (const BoardProfile& b : kBoards)
    if (b.name == name) return b;
  throw InputError("--board", name, "unknown board (duemilanove or uno)");
}

}  // namespace obsctl::board
