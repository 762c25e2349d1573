/*
  bench_io.h - what the simavr bench programs (step_cycles.c, step_bench.c) share: printf
  on UART0 at 1 Mbaud, polled (simavr echoes each line), Timer1 at the CPU clock for
  cycle counts, and the end of a run (the last byte out, then SLEEP with interrupts off,
  which stops simavr).
*/
#ifndef OBSCTL_BENCH_IO_H
#define OBSCTL_BENCH_IO_H

#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
#include <stdio.h>

static int bench_put(char c, FILE *f)
{
  (void)f;
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  UDR0 = (uint8_t)c;
  return 0;
}

static FILE bench_out = FDEV_SETUP_STREAM(bench_put, NULL, _FDEV_SETUP_WRITE);

static void bench_start(void)
{
  UCSR0B = 1 << TXEN0;
  UCSR0C = 3 << UCSZ00;
  UBRR0L = 0;
  stdout = &bench_out;
  TCCR1A = 0;
  TCCR1B = 1 << CS10;
}

static void bench_end(void)
{
  while (!(UCSR0A & (1 << TXC0))) {
  }
  cli();
  sleep_enable();
  sleep_cpu();
}

#endif
