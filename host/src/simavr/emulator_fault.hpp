// A fault (SIGSEGV, SIGBUS, SIGILL, SIGFPE) inside libsimavr while it executes a firmware
// is the firmware's doing: simavr decodes whatever the flash holds and indexes its own
// arrays with the guest's registers, and a damaged program can reach past what the
// Simulator guards (simulator.cpp, guardDataSpace and guardFlashSpace). Such a fault ends
// the process with exit 2 (bad input) and one line on stderr,
//   obsctl: firmware ELF PATH crashed the emulator (SIGSEGV in libsimavr) at PC 0x01a2
// instead of a signal death. Nothing is written at that point: outputs are renamed into
// place only after a run, and the handler only writes the line and calls _exit.
//
// A fault anywhere else, our own callbacks that simavr calls included (HostCodeScope),
// is a bug of ours and goes on to the handler that was there before (the default, or
// AddressSanitizer's, which then reports it).
#pragma once

struct avr_t;

namespace obsctl::sim {

// While one lives on this thread, a fault that is not inside a HostCodeScope is the
// emulator's. `firmware` names the program ("firmware ELF specs/x.elf"), and must outlive
// the scope. Scopes do not nest.
class EmulatorFaultScope {
 public:
  EmulatorFaultScope(const avr_t* core, const char* firmware);
  ~EmulatorFaultScope();
  EmulatorFaultScope(const EmulatorFaultScope&) = delete;
  EmulatorFaultScope& operator=(const EmulatorFaultScope&) = delete;
};

// Our code that simavr calls back inside a run (IRQ hooks, cycle timers, the logger).
class HostCodeScope {
 public:
  HostCodeScope();
  ~HostCodeScope();
  HostCodeScope(const HostCodeScope&) = delete;
  HostCodeScope& operator=(const HostCodeScope&) = delete;
};

}  // namespace obsctl::sim
