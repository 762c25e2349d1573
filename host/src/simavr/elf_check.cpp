#include "simavr/elf_check.hpp"

#include <elf.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <vector>

#include "simavr/simulator.hpp"
#include "spec/limits.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::sim {
namespace {

// The .mmcu tags simavr 1.6 acts on (simavr/avr/avr_mcu_section.h).
enum MmcuTag : std::uint8_t {
  kTagEnd = 0,
  kTagName = 1,
  kTagFrequency = 2,
  kTagVcc = 3,
  kTagAvcc = 4,
  kTagAref = 5,
  kTagSimavrCommand = 10,
  kTagSimavrConsole = 11,
  kTagVcdFilename = 12,
  kTagVcdPeriod = 13,
  kTagVcdTrace = 14,
  kTagVcdPortPin = 15,
  kTagVcdIrq = 16,
  kTagPortExternalPull = 17,
};

constexpr std::size_t kMmcuNameBytes = 64;     // elf_firmware_t::mmcu
constexpr std::uint64_t kMaxFlashBytes = 256u * 1024u;  // the largest AVR's flash
constexpr std::uint64_t kMaxSymbols = 100000;  // simavr sorts them by insertion

class Checker {
 public:
  Checker(std::string path, std::string bytes) : path_(std::move(path)), bytes_(std::move(bytes)) {}

  ElfFacts run() {
    header();
    sections();
    return facts_;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const { throw SimError(path_ + ": not a usable AVR ELF: " + why); }

  bool within(std::uint64_t offset, std::uint64_t size) const {
    return offset <= bytes_.size() && size <= bytes_.size() - offset;
  }

  template <typename T>
  T at(std::uint64_t offset) const {
    T value{};
    std::memcpy(&value, bytes_.data() + offset, sizeof value);
    return value;
  }

  void header() {
    if (bytes_.size() < sizeof(Elf32_Ehdr)) fail("shorter than an ELF header");
    eh_ = at<Elf32_Ehdr>(0);
    if (std::memcmp(eh_.e_ident, ELFMAG, SELFMAG) != 0) fail("no ELF magic");
    if (eh_.e_ident[EI_CLASS] != ELFCLASS32) fail("not a 32-bit ELF (an AVR ELF is ELFCLASS32)");
    if (eh_.e_ident[EI_DATA] != ELFDATA2LSB) fail("not little-endian");
    if (eh_.e_ident[EI_VERSION] != EV_CURRENT || eh_.e_version != EV_CURRENT) fail("unknown ELF version");
    if (eh_.e_machine != EM_AVR) fail("e_machine " + std::to_string(eh_.e_machine) + ", not EM_AVR (83)");
    if (eh_.e_ehsize != sizeof(Elf32_Ehdr)) fail("e_ehsize " + std::to_string(eh_.e_ehsize));
    if (eh_.e_phnum != 0 &&
        (eh_.e_phentsize != sizeof(Elf32_Phdr) ||
         !within(eh_.e_phoff, static_cast<std::uint64_t>(eh_.e_phnum) * sizeof(Elf32_Phdr))))
      fail("program headers outside the file");
    if (eh_.e_shnum == 0 || eh_.e_shnum >= SHN_LORESERVE) fail("no section table, or an extended one");
    if (eh_.e_shentsize != sizeof(Elf32_Shdr)) fail("e_shentsize " + std::to_string(eh_.e_shentsize));
    if (!within(eh_.e_shoff, static_cast<std::uint64_t>(eh_.e_shnum) * sizeof(Elf32_Shdr)))
      fail("section table outside the file");
    if (eh_.e_shstrndx == SHN_UNDEF || eh_.e_shstrndx >= eh_.e_shnum) fail("no section name table");
    for (std::uint16_t i = 0; i < eh_.e_shnum; ++i) shdrs_.push_back(at<Elf32_Shdr>(eh_.e_shoff + i * sizeof(Elf32_Shdr)));
  }

  // A string table: inside the file, ending in NUL, so every name in it ends too.
  void stringTable(std::uint32_t index, const char* what) const {
    const Elf32_Shdr& s = shdrs_[index];
    if (s.sh_type != SHT_STRTAB) fail(std::string(what) + " is not a string table");
    if (s.sh_size == 0 || bytes_[s.sh_offset + s.sh_size - 1] != '\0') fail(std::string(what) + " does not end in NUL");
  }

  void sections() {
    for (std::size_t i = 0; i < shdrs_.size(); ++i) {
      const Elf32_Shdr& s = shdrs_[i];
      if (s.sh_type != SHT_NOBITS && s.sh_type != SHT_NULL && !within(s.sh_offset, s.sh_size))
        fail("section " + std::to_string(i) + " lies outside the file");
    }
    stringTable(eh_.e_shstrndx, "the section name table");
    const Elf32_Shdr& names = shdrs_[eh_.e_shstrndx];
    std::map<std::string, const Elf32_Shdr*> byName;
    for (std::size_t i = 0; i < shdrs_.size(); ++i) {
      const Elf32_Shdr& s = shdrs_[i];
      if (s.sh_name >= names.sh_size) fail("section " + std::to_string(i) + "'s name lies outside the name table");
      const std::string name(bytes_.c_str() + names.sh_offset + s.sh_name);
      byName[name] = &s;  // simavr keeps the last section of a name
      if (s.sh_type == SHT_SYMTAB) symbols(s, i);
    }
    const auto data = [&](const char* name) -> const Elf32_Shdr* {
      const auto it = byName.find(name);
      if (it == byName.end()) return nullptr;
      // simavr copies these from libelf's data buffer, which a NOBITS or NULL section lacks
      // and which libelf refuses to build for a typed section of the wrong size.
      if (it->second->sh_type != SHT_PROGBITS) fail(std::string(name) + " is not a PROGBITS section");
      return it->second;
    };
    const Elf32_Shdr* text = data(".text");
    const Elf32_Shdr* dataSection = data(".data");
    if (text == nullptr || text->sh_size == 0) fail("no .text");
    facts_.flashBytes = static_cast<std::uint64_t>(text->sh_size) + (dataSection ? dataSection->sh_size : 0);
    if (facts_.flashBytes > kMaxFlashBytes)
      fail(".text and .data hold " + std::to_string(facts_.flashBytes) + " bytes, more than any AVR's flash");
    data(".eeprom");
    if (const auto* fuse = data(".fuse")) facts_.fuseBytes = fuse->sh_size;
    // simavr 1.6 reads .lock from .fuse's data: a .lock without a .fuse would be a NULL read.
    if (data(".lock") && byName.count(".fuse") == 0) fail(".lock without .fuse");
    if (const auto it = byName.find(".bss");
        it != byName.end() && it->second->sh_type != SHT_NOBITS && it->second->sh_type != SHT_PROGBITS)
      fail(".bss is neither NOBITS nor PROGBITS");
    if (const auto* mmcuSection = data(".mmcu")) mmcu(*mmcuSection);
  }

  void symbols(const Elf32_Shdr& s, std::size_t index) const {
    const std::string where = "symbol table (section " + std::to_string(index) + ")";
    if (s.sh_entsize != sizeof(Elf32_Sym) || s.sh_size % sizeof(Elf32_Sym) != 0) fail(where + ": bad entry size");
    const std::uint64_t count = s.sh_size / sizeof(Elf32_Sym);
    if (count > kMaxSymbols) fail(where + ": " + std::to_string(count) + " symbols, more than " + std::to_string(kMaxSymbols));
    if (s.sh_link == SHN_UNDEF || s.sh_link >= shdrs_.size()) fail(where + ": no string table");
    stringTable(s.sh_link, "the symbol name table");
    const Elf32_Shdr& strings = shdrs_[s.sh_link];
    for (std::uint64_t k = 0; k < count; ++k) {
      const auto sym = at<Elf32_Sym>(s.sh_offset + k * sizeof(Elf32_Sym));
      if (sym.st_name >= strings.sh_size) fail(where + ": symbol " + std::to_string(k) + "'s name lies outside its table");
    }
  }

  // simavr walks the tags with no bound on their lengths and copies names into fixed fields.
  void mmcu(const Elf32_Shdr& s) const {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes_.data() + s.sh_offset);
    std::uint64_t left = s.sh_size;
    while (left > 0) {
      if (left < 2) fail(".mmcu ends inside a tag");
      const std::uint8_t tag = p[0];
      const std::uint8_t len = p[1];
      if (2u + len > left) fail(".mmcu tag " + std::to_string(tag) + " runs past the section");
      const unsigned char* value = p + 2;
      switch (tag) {
        case kTagName:
          if (std::memchr(value, '\0', std::min<std::size_t>(len, kMmcuNameBytes)) == nullptr)
            fail(".mmcu MCU name is not a NUL-terminated string under " + std::to_string(kMmcuNameBytes) + " bytes");
          break;
        case kTagFrequency: case kTagVcc: case kTagAvcc: case kTagAref: case kTagPortExternalPull: case kTagVcdPeriod:
          if (len < 4) fail(".mmcu tag " + std::to_string(tag) + " is shorter than its 4-byte value");
          break;
        case kTagSimavrCommand: case kTagSimavrConsole:
          if (len < 2) fail(".mmcu tag " + std::to_string(tag) + " is shorter than its address");
          break;
        case kTagVcdFilename: case kTagVcdTrace: case kTagVcdPortPin: case kTagVcdIrq:
          // simavr would open a trace file of the ELF's choosing; obsctl writes its own (--vcd).
          fail(".mmcu asks simavr for a VCD trace (tag " + std::to_string(tag) + "); use obsctl simavr --vcd");
        default:
          break;
      }
      p += 2u + len;
      left -= 2u + len;
    }
  }

  std::string path_;
  std::string bytes_;
  Elf32_Ehdr eh_{};
  std::vector<Elf32_Shdr> shdrs_;
  ElfFacts facts_;
};

}  // namespace

ElfFacts checkAvrElf(const std::string& path) {
  std::string bytes;
  try {
    bytes = readFile(path, limits::kMaxElfBytes);
  } catch (const FileTooLarge& e) {
    throw SimError(path + ": " + e.what());
  } catch (const std::runtime_error&) {
    throw SimError("cannot open firmware " + path);
  }
  return Checker(path, std::move(bytes)).run();
}

}  // namespace obsctl::sim
