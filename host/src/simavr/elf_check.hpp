// What libsimavr's ELF reader trusts, checked before it sees the file: it reads the header
// as a 32-bit ELF whatever the class, follows every section name, symbol name and .mmcu
// tag without a bound, and copies sections into fixed-size fields. A file it would misread
// is refused here with the reason.
#pragma once

#include <cstdint>
#include <string>

namespace obsctl::sim {

struct ElfFacts {
  std::uint64_t flashBytes = 0;  // .text + .data, what simavr loads into flash
  std::uint64_t fuseBytes = 0;   // .fuse
};

// Throws SimError naming the file and what is wrong with it.
ElfFacts checkAvrElf(const std::string& path);

}  // namespace obsctl::sim
