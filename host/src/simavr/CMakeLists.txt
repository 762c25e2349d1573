# simavr harness: runs a firmware ELF and exposes its UART0 frames and pin edges.
# simavr's include dirs come in through the imported target, so they are SYSTEM includes.
pkg_check_modules(SIMAVR REQUIRED IMPORTED_TARGET simavr)
find_library(OBSCTL_LIBELF elf REQUIRED)
obsctl_module(obsctl_simavr
  SOURCES elf_check.cpp emulator_fault.cpp interrupt_timer.cpp pin_trace.cpp simulator.cpp
  DEPS obsctl_link obsctl_common_protocol obsctl_util PkgConfig::SIMAVR ${OBSCTL_LIBELF})
