// `obsctl memory-budget ELF`: the firmware build's rule on flash and static RAM
// (budget/memory_budget.hpp), against the limits Makefile.avr reads from the board header,
// or a bootloader against the board's boot section.
#include <iostream>

#include "board/board_profile.hpp"
#include "budget/memory_budget.hpp"
#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"

namespace obsctl::cli {

int runMemoryBudget(const MemoryBudgetOptions& o, const CommonOptions&) {
  budget::MemoryLimits limits;
  if (o.bootSection) {
    limits.where = o.board + "'s boot section";
    limits.flashBytes = board::boardProfile(o.board).bootSectionBytes();
  } else {
    limits.where = o.board;
    limits.flashBytes = o.flashBytes;
    limits.staticRamBytes = o.ramBytes;
  }
  const budget::MemoryUse use = budget::readMemoryUse(o.elf);
  if (!budget::fits(use, limits)) {
    std::cerr << budget::memoryRefusal(o.elf, use, limits) << "\n";
    return exit_code::notCertified;
  }
  std::cout << budget::memoryLine(o.elf, use, limits) << "\n";
  return exit_code::ok;
}

}  // namespace obsctl::cli
