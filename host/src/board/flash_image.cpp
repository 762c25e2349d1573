#include "board/flash_image.hpp"

#include <cstdio>
#include <filesystem>

#include "spec/input_error.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::board {

namespace {

std::string hex(std::uint32_t a) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X", a);
  return buf;
}

}  // namespace

void checkFitsBootSection(const BoardProfile& board, const HexImage& bootloader, const std::string& path) {
  const std::uint32_t first = bootloader.begin()->first;
  const std::uint32_t last = bootloader.rbegin()->first;
  if (first >= board.bootStart && last < board.flashBytes) return;
  std::size_t outside = 0;
  for (const auto& entry : bootloader)
    if (entry.first < board.bootStart || entry.first >= board.flashBytes) ++outside;
  const std::string section = hex(board.bootStart) + "-" + hex(board.flashBytes - 1);
  throw InputError(path, "", "does not fit " + board.name + "'s boot section " + section + " (" +
                                 std::to_string(board.bootSectionBytes()) + " bytes): it spans " + hex(first) +
                                 "-" + hex(last) + ", " + std::to_string(outside) + " of its " +
                                 std::to_string(bootloader.size()) + " bytes outside" +
                                 (board.whenItDoesNotFit.empty() ? "" : "; " + board.whenItDoesNotFit));
}

sim::FlashImage boardFlash(const BoardProfile& board, const std::string& bootloaderPath, const std::string& flashFile) {
  const HexImage boot = readIntelHex(bootloaderPath);
  checkFitsBootSection(board, boot, bootloaderPath);
  sim::FlashImage image;
  image.mcu = board.mcu;
  image.frequencyHz = board.frequencyHz;
  image.resetAddress = board.bootStart;
  image.bytes.assign(board.flashBytes, 0xFF);
  if (!flashFile.empty() && std::filesystem::exists(flashFile)) {
    std::string kept;
    try {
      // One byte past the flash is enough to tell a wrong size (and keeps /dev/zero finite).
      kept = readFile(flashFile, board.flashBytes + 1);
    } catch (const FileTooLarge&) {
      throw InputError(flashFile, "", "is larger than a " + board.name + "'s " + std::to_string(board.flashBytes) + "-byte flash");
    } catch (const std::runtime_error&) {
      throw InputError(flashFile, "", "cannot read the flash file");
    }
    if (kept.size() != board.flashBytes)
      throw InputError(flashFile, "", "is " + std::to_string(kept.size()) + " bytes, not a " + board.name + "'s " +
                                          std::to_string(board.flashBytes) + "-byte flash");
    image.bytes.assign(kept.begin(), kept.end());
  }
  // The boot section is the bootloader's alone, whatever the file held there.
  std::fill(image.bytes.begin() + board.bootStart, image.bytes.end(), 0xFF);
  for (const auto& [address, value] : boot) image.bytes[address] = value;
  return image;
}

void saveFlash(const std::string& path, const sim::Simulator& chip) {
  writeFileAtomically(path, std::string(reinterpret_cast<const char*>(chip.flash()), chip.flashSize()));
}

}  // namespace obsctl::board
