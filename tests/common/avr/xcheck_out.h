/* xcheck_out.h - line output for the AVR-vs-host cross-checks (xcheck.c,
   fixed_xcheck.c): UART0 on the AVR (simavr echoes it), stdout on the host. */
#ifndef OBSCTL_XCHECK_OUT_H
#define OBSCTL_XCHECK_OUT_H

#include <stdint.h>

#ifdef __AVR__
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

static void out_init(void)
{
  UCSR0A = 0;
  UCSR0C = (uint8_t)((1 << UCSZ01) | (1 << UCSZ00));
  UBRR0H = 0;
  UBRR0L = 0;
  UCSR0B = (uint8_t)(1 << TXEN0);
}

static void out_char(char c)
{
  while (!(UCSR0A & (1 << UDRE0))) {
  }
  UDR0 = (uint8_t)c;
}

static void out_done(void)
{
  while (!(UCSR0A & (1 << TXC0))) {
  }
  cli();
  sleep_enable();
  sleep_cpu(); /* simavr exits on sleep with interrupts off */
}
#else
#include <stdio.h>
static void out_init(void) {}
static void out_char(char c) { putchar(c); }
static void out_done(void) { fflush(stdout); }
#endif

static void out_str(const char *s)
{
  while (*s) {
    out_char(*s++);
  }
}

static void out_hex8(uint8_t v)
{
  static const char digits[] = "0123456789abcdef";
  out_char(digits[v >> 4]);
  out_char(digits[v & 15u]);
}

static void out_hex16(uint16_t v) { out_hex8((uint8_t)(v >> 8)); out_hex8((uint8_t)v); }
static void out_hex32(uint32_t v) { out_hex16((uint16_t)(v >> 16)); out_hex16((uint16_t)v); }

#endif
