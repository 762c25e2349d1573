#include "board/intel_hex.hpp"

#include <sstream>
#include <vector>

#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/limits.hpp"

namespace obsctl::board {

namespace {

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

HexImage readIntelHex(const std::string& path) {
  std::istringstream in(readInputFile(path, "HEX file", limits::kMaxHexBytes));
  HexImage image;
  std::uint32_t base = 0;
  bool ended = false;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string where = "line " + std::to_string(number);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (ended) throw InputError(path, where, "record after the end-of-file record");
    if (line[0] != ':' || line.size() % 2 != 1 || line.size() < 11)
      throw InputError(path, where, "not an Intel HEX record");
    std::vector<std::uint8_t> rec;
    for (std::size_t i = 1; i < line.size(); i += 2) {
      const int hi = hexDigit(line[i]);
      const int lo = hexDigit(line[i + 1]);
      if (hi < 0 || lo < 0) throw InputError(path, where, "not a hex digit");
      rec.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
    }
    const std::size_t count = rec[0];
    if (rec.size() != count + 5) throw InputError(path, where, "byte count does not match the record's length");
    std::uint8_t sum = 0;
    for (const std::uint8_t b : rec) sum = static_cast<std::uint8_t>(sum + b);
    if (sum != 0) throw InputError(path, where, "checksum mismatch");
    const std::uint32_t offset = static_cast<std::uint32_t>(rec[1] << 8 | rec[2]);
    const std::uint8_t* data = rec.data() + 4;
    switch (rec[3]) {
      case 0x00:
        for (std::size_t i = 0; i < count; ++i) image[base + offset + static_cast<std::uint32_t>(i)] = data[i];
        break;
      case 0x01: ended = true; break;
      case 0x02:
        if (count != 2) throw InputError(path, where, "extended segment address record without 2 bytes");
        base = static_cast<std::uint32_t>(data[0] << 8 | data[1]) << 4;
        break;
      case 0x04:
        if (count != 2) throw InputError(path, where, "extended linear address record without 2 bytes");
        base = static_cast<std::uint32_t>(data[0] << 8 | data[1]) << 16;
        break;
      case 0x03:
      case 0x05: break;
      default: throw InputError(path, where, "unknown record type " + std::to_string(rec[3]));
    }
  }
  if (!ended) throw InputError(path, "", "no end-of-file record (truncated?)");
  if (image.empty()) throw InputError(path, "", "no data");
  return image;
}

}  // namespace obsctl::board
