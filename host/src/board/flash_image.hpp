// A board's flash: the application part from a file kept between runs (or erased), the boot
// section holding the bootloader. A bootloader image that does not fit the board's boot
// section is refused: bytes below it would overwrite the application's space, bytes past
// the end of the flash are lost and leave the bootloader truncated.
#pragma once

#include <string>

#include "board/board_profile.hpp"
#include "board/intel_hex.hpp"
#include "simavr/simulator.hpp"

namespace obsctl::board {

// Throws InputError naming the file and the bytes that do not fit.
void checkFitsBootSection(const BoardProfile& board, const HexImage& bootloader, const std::string& path);

// flashFile empty or absent: an erased application section. Throws InputError for a
// flash file of the wrong size, or a bootloader that does not fit.
sim::FlashImage boardFlash(const BoardProfile& board, const std::string& bootloaderPath, const std::string& flashFile);

// The chip's whole flash, temp file then rename.
void saveFlash(const std::string& path, const sim::Simulator& chip);

}  // namespace obsctl::board
