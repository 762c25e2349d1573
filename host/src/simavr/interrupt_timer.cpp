#include "simavr/interrupt_timer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "simavr/emulator_fault.hpp"
#include "simavr/simavr_c.hpp"

namespace obsctl::sim {

InterruptTimer::InterruptTimer(Simulator& sim, std::uint8_t vector, std::uint8_t nestedVector) : sim_(sim) {
  irqs_ = avr_get_interrupt_irq(sim.raw(), vector);
  nestedIrqs_ = avr_get_interrupt_irq(sim.raw(), nestedVector);
  if (irqs_ == nullptr || nestedIrqs_ == nullptr)
    throw std::runtime_error("simavr has no interrupt vector " + std::to_string(irqs_ ? nestedVector : vector) +
                             " on " + sim.mcu());
  avr_irq_register_notify(irqs_ + AVR_INT_IRQ_PENDING, pendingHook, this);
  avr_irq_register_notify(irqs_ + AVR_INT_IRQ_RUNNING, runningHook, this);
  avr_irq_register_notify(nestedIrqs_ + AVR_INT_IRQ_RUNNING, nestedHook, this);
}

InterruptTimer::~InterruptTimer() {
  avr_irq_unregister_notify(irqs_ + AVR_INT_IRQ_PENDING, pendingHook, this);
  avr_irq_unregister_notify(irqs_ + AVR_INT_IRQ_RUNNING, runningHook, this);
  avr_irq_unregister_notify(nestedIrqs_ + AVR_INT_IRQ_RUNNING, nestedHook, this);
}

void InterruptTimer::reset() {
  timing_ = {};
  armed_ = false;
}

void InterruptTimer::pendingHook(avr_irq_t*, std::uint32_t value, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<InterruptTimer*>(param);
  if (value == 0) return;  // serviced
  self->pendingAt_ = self->sim_.cycle();
  self->armed_ = true;
  self->nested_ = false;
}

void InterruptTimer::runningHook(avr_irq_t*, std::uint32_t value, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<InterruptTimer*>(param);
  if (value != 0 || !self->armed_) return;  // entered, or a handler from before reset()
  const auto cycles = static_cast<std::uint32_t>(self->sim_.cycle() - self->pendingAt_);
  InterruptTiming& t = self->timing_;
  ++t.count;
  if (self->nested_) {
    ++t.nestedCount;
    t.worstNested = std::max(t.worstNested, cycles);
  } else {
    t.worst = std::max(t.worst, cycles);
  }
  self->armed_ = false;
}

void InterruptTimer::nestedHook(avr_irq_t*, std::uint32_t value, void* param) {
  const HostCodeScope host;
  auto* self = static_cast<InterruptTimer*>(param);
  if (value != 0 && self->armed_) self->nested_ = true;
}

}  // namespace obsctl::sim
