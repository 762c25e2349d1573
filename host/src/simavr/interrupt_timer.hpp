// How long an interrupt takes, as simavr sees it: from the moment its vector becomes
// pending (for a timer's compare interrupt, the compare match: the tick) to the RETI of
// its handler, so a figure holds the entry latency, the handler and every interrupt
// nested in it, without trusting the firmware's own count. Ticks during which a second
// vector ran (a UART RX interrupt: a command arriving) are kept apart.
#pragma once

#include <cstdint>

#include "simavr/simulator.hpp"

namespace obsctl::sim {

struct InterruptTiming {
  std::uint64_t count = 0;      // handlers timed
  std::uint32_t worst = 0;      // cycles, pending to RETI, with no `nested` vector in it
  std::uint32_t worstNested = 0;  // the same over the handlers the nested vector interrupted
  std::uint64_t nestedCount = 0;
};

class InterruptTimer {
 public:
  // Vector numbers as the MCU's datasheet numbers them (simavr's). Throws when simavr has
  // no such vector for this MCU.
  InterruptTimer(Simulator& sim, std::uint8_t vector, std::uint8_t nestedVector);
  ~InterruptTimer();
  // simavr holds `this` in its IRQ hooks.
  InterruptTimer(const InterruptTimer&) = delete;
  InterruptTimer& operator=(const InterruptTimer&) = delete;

  // Figures from now on (a handler already running is not counted).
  void reset();
  const InterruptTiming& timing() const { return timing_; }

 private:
  static void pendingHook(avr_irq_t* irq, std::uint32_t value, void* param);
  static void runningHook(avr_irq_t* irq, std::uint32_t value, void* param);
  static void nestedHook(avr_irq_t* irq, std::uint32_t value, void* param);

  Simulator& sim_;
  avr_irq_t* irqs_ = nullptr;
  avr_irq_t* nestedIrqs_ = nullptr;
  bool armed_ = false;  // pending seen since the last reset
  bool nested_ = false;
  std::uint64_t pendingAt_ = 0;
  InterruptTiming timing_;
};

}  // namespace obsctl::sim
