// The simavr C headers, in one place. They are not warning-clean under -Wpedantic
// (zero-length arrays, anonymous structs), so they are marked as system headers here
// rather than silencing those warnings for our own code.
#pragma once

#pragma GCC system_header

#include <simavr/sim_avr.h>
#include <simavr/sim_cycle_timers.h>
#include <simavr/sim_elf.h>
#include <simavr/sim_interrupts.h>
#include <simavr/sim_io.h>
#include <simavr/sim_irq.h>
#include <simavr/sim_regbit.h>
#include <simavr/avr_extint.h>
#include <simavr/avr_ioport.h>
#include <simavr/avr_uart.h>
