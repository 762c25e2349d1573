#include "budget/memory_budget.hpp"

#include <gelf.h>
#include <libelf.h>

#include <cstdio>
#include <memory>

#include "spec/input_error.hpp"
#include "spec/input_file.hpp"

namespace obsctl::budget {
namespace {

constexpr std::uint64_t kRamStart = 0x800000;  // avr-gcc's data address space
constexpr std::uint64_t kRamEnd = 0x810000;    // EEPROM from here

struct ElfEnd {
  void operator()(Elf* e) const { elf_end(e); }
};

std::string percent(std::uint64_t used, std::uint64_t limit) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", limit == 0 ? 0.0 : 100.0 * static_cast<double>(used) / static_cast<double>(limit));
  return buf;
}

}  // namespace

MemoryUse readMemoryUse(const std::string& elfPath) {
  std::string bytes = readInputFile(elfPath, "firmware ELF", limits::kMaxElfBytes);
  if (elf_version(EV_CURRENT) == EV_NONE) throw InputError(elfPath, "", std::string("libelf: ") + elf_errmsg(-1));
  const std::unique_ptr<Elf, ElfEnd> elf(elf_memory(bytes.data(), bytes.size()));
  if (!elf || elf_kind(elf.get()) != ELF_K_ELF) throw InputError(elfPath, "", "not an ELF file");
  GElf_Ehdr eh;
  if (gelf_getehdr(elf.get(), &eh) == nullptr || gelf_getclass(elf.get()) != ELFCLASS32 || eh.e_machine != EM_AVR)
    throw InputError(elfPath, "e_machine", "not a 32-bit AVR ELF");
  MemoryUse use;
  for (Elf_Scn* scn = elf_nextscn(elf.get(), nullptr); scn != nullptr; scn = elf_nextscn(elf.get(), scn)) {
    GElf_Shdr sh;
    if (gelf_getshdr(scn, &sh) == nullptr) throw InputError(elfPath, "section table", elf_errmsg(-1));
    if ((sh.sh_flags & SHF_ALLOC) == 0 || sh.sh_size == 0) continue;
    const bool inRam = sh.sh_addr >= kRamStart && sh.sh_addr < kRamEnd;
    const bool hasBytes = sh.sh_type != SHT_NOBITS;
    if (sh.sh_addr < kRamStart && hasBytes) use.flashBytes += sh.sh_size;
    if (inRam) {
      use.staticRamBytes += sh.sh_size;
      if (hasBytes) use.flashBytes += sh.sh_size;  // .data's initial values
    }
  }
  return use;
}

bool fits(const MemoryUse& use, const MemoryLimits& limits) {
  return use.flashBytes <= limits.flashBytes && (!limits.staticRamBytes || use.staticRamBytes <= *limits.staticRamBytes);
}

std::string memoryLine(const std::string& elfPath, const MemoryUse& use, const MemoryLimits& limits) {
  std::string line = elfPath + " on " + limits.where + ": flash " + std::to_string(use.flashBytes) + " / " +
                     std::to_string(limits.flashBytes) + " bytes (" + percent(use.flashBytes, limits.flashBytes) + ")";
  if (limits.staticRamBytes)
    line += ", static RAM " + std::to_string(use.staticRamBytes) + " / " + std::to_string(*limits.staticRamBytes) +
            " bytes (" + percent(use.staticRamBytes, *limits.staticRamBytes) + ")";
  return line;
}

std::string memoryRefusal(const std::string& elfPath, const MemoryUse& use, const MemoryLimits& limits) {
  if (use.flashBytes > limits.flashBytes)
    return "error: " + elfPath + ": flash " + std::to_string(use.flashBytes) + " bytes, over the " +
           std::to_string(limits.flashBytes) + " of " + limits.where;
  if (limits.staticRamBytes && use.staticRamBytes > *limits.staticRamBytes)
    return "error: " + elfPath + ": static RAM " + std::to_string(use.staticRamBytes) + " bytes, over the " +
           std::to_string(*limits.staticRamBytes) + " of " + limits.where + " (the stack needs the rest)";
  return "";
}

}  // namespace obsctl::budget
