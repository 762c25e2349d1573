// Intel HEX, as avr-objcopy writes it and bootloaders ship: data records (00), end (01),
// extended segment and linear addresses (02, 04); start addresses (03, 05) carry nothing
// for an AVR and are skipped. Every record's checksum is checked.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace obsctl::board {

// Address -> byte, as the records placed them (a byte written twice keeps the last).
using HexImage = std::map<std::uint32_t, std::uint8_t>;

// Throws InputError naming the file, the line and the reason.
HexImage readIntelHex(const std::string& path);

}  // namespace obsctl::board
