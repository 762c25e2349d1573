#include "simavr/emulator_fault.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstring>
#include <mutex>

#include "simavr/simavr_c.hpp"

namespace obsctl::sim {
namespace {

constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGILL, SIGFPE};

// Read by the handler on the faulting thread (these signals go to the thread that caused
// them). volatile: the handler may run between any two instructions of the scopes.
thread_local const avr_t* volatile tCore = nullptr;
thread_local const char* volatile tFirmware = nullptr;
thread_local volatile int tHostDepth = 0;

struct sigaction gPrevious[sizeof kSignals / sizeof kSignals[0]];
std::once_flag gInstalled;

const char* signalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGILL: return "SIGILL";
    case SIGFPE: return "SIGFPE";
  }
  return "a signal";
}

// Only async-signal-safe calls from here on: write, _exit, sigaction, raise.
void put(const char* s) {
  std::size_t n = 0;
  while (s[n]) ++n;
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w;
    n -= static_cast<std::size_t>(w);
  }
}

// At least four digits, as simavr prints a PC.
void putHex(unsigned long v) {
  char buf[2 + 2 * sizeof v + 1];
  char* p = buf + sizeof buf - 1;
  *p = '\0';
  for (int digits = 0; digits < 4 || v != 0; ++digits, v >>= 4) *--p = "0123456789abcdef"[v & 0xFu];
  *--p = 'x';
  *--p = '0';
  put(p);
}

void onFault(int sig, siginfo_t* info, void* context) {
  const avr_t* core = tCore;
  if (core && tHostDepth == 0) {
    put("obsctl: ");
    put(tFirmware ? tFirmware : "the firmware");
    put(" crashed the emulator (");
    put(signalName(sig));
    put(" in libsimavr) at PC ");
    putHex(core->pc);
    put(": the program is damaged or not built for this MCU\n");
    ::_exit(2);
  }
  std::size_t i = 0;
  while (kSignals[i] != sig) ++i;
  const struct sigaction& previous = gPrevious[i];
  if ((previous.sa_flags & SA_SIGINFO) && previous.sa_sigaction) {
    previous.sa_sigaction(sig, info, context);
    return;
  }
  if (previous.sa_handler != SIG_DFL && previous.sa_handler != SIG_IGN) {
    previous.sa_handler(sig);
    return;
  }
  // The default action: reinstalled, and the signal raised again (a fault also recurs
  // when the instruction is retried on return).
  ::sigaction(sig, &previous, nullptr);
  ::raise(sig);
}

void install() {
  for (std::size_t i = 0; i < sizeof kSignals / sizeof kSignals[0]; ++i) {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = onFault;
    sa.sa_flags = SA_SIGINFO | SA_ONSTACK;
    sigemptyset(&sa.sa_mask);
    ::sigaction(kSignals[i], &sa, &gPrevious[i]);
  }
}

}  // namespace

EmulatorFaultScope::EmulatorFaultScope(const avr_t* core, const char* firmware) {
  // Installed once and left in place: it passes on every fault outside a scope.
  std::call_once(gInstalled, install);
  tFirmware = firmware;
  tHostDepth = 0;
  tCore = core;
}

EmulatorFaultScope::~EmulatorFaultScope() {
  tCore = nullptr;
  tFirmware = nullptr;
}

HostCodeScope::HostCodeScope() { tHostDepth = tHostDepth + 1; }
HostCodeScope::~HostCodeScope() { tHostDepth = tHostDepth - 1; }

}  // namespace obsctl::sim
