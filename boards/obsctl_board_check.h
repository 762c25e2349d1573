/*
  obsctl_board_check.h - refuses, at compile time, what the board cannot do with the
  spec's firmware settings. Included by the firmware after the board header and the
  generated obsctl_gains.h. Derives the tick and UART register values on the way, so
  nothing is computed twice.
*/
#ifndef OBSCTL_BOARD_CHECK_H
#define OBSCTL_BOARD_CHECK_H

#if !defined(OBSCTL_BOARD_F_CPU) || !defined(OBSCTL_RATE_HZ) || !defined(OBSCTL_BAUD)
#error "include the board header and obsctl_gains.h first"
#endif

#if OBSCTL_BOARD_TICK_TIMER != 1
#error "the firmware makes the tick with Timer1 (16 bit) only"
#endif

/* ---- tick: the smallest prescaler whose compare value fits 16 bits, and the rate
   must divide the clock exactly (an inexact rate would make dt a lie). */
#define OBSCTL_TICK_FITS(presc) \
  (OBSCTL_BOARD_F_CPU % ((presc) * OBSCTL_RATE_HZ) == 0 && OBSCTL_BOARD_F_CPU / ((presc) * OBSCTL_RATE_HZ) <= 65536UL)
#if OBSCTL_RATE_HZ < 1
#error "loop rate must be at least 1 Hz"
#elif OBSCTL_TICK_FITS(1)
#define OBSCTL_TICK_PRESCALER 1UL
#define OBSCTL_TICK_CS_BITS 1u
#elif OBSCTL_TICK_FITS(8)
#define OBSCTL_TICK_PRESCALER 8UL
#define OBSCTL_TICK_CS_BITS 2u
#elif OBSCTL_TICK_FITS(64)
#define OBSCTL_TICK_PRESCALER 64UL
#define OBSCTL_TICK_CS_BITS 3u
#elif OBSCTL_TICK_FITS(256)
#define OBSCTL_TICK_PRESCALER 256UL
#define OBSCTL_TICK_CS_BITS 4u
#elif OBSCTL_TICK_FITS(1024)
#define OBSCTL_TICK_PRESCALER 1024UL
#define OBSCTL_TICK_CS_BITS 5u
#else
#error "Timer1 cannot make OBSCTL_RATE_HZ from this clock: no prescaler divides it exactly into 16 bits"
#endif
#define OBSCTL_TICK_TOP (OBSCTL_BOARD_F_CPU / (OBSCTL_TICK_PRESCALER * OBSCTL_RATE_HZ) - 1UL)
#define OBSCTL_TICK_CYCLES (OBSCTL_BOARD_F_CPU / OBSCTL_RATE_HZ)

/* ---- UART: U2X0 = 0 unless double speed is closer; refuse more than the tolerance. */
#define OBSCTL_UBRR_FOR(div) ((OBSCTL_BOARD_F_CPU + (div) * OBSCTL_BAUD / 2) / ((div) * OBSCTL_BAUD) - 1)
#define OBSCTL_BAUD_ERR_NUM(div) \
  ((OBSCTL_BOARD_F_CPU > (div) * (OBSCTL_UBRR_FOR(div) + 1) * OBSCTL_BAUD) \
       ? OBSCTL_BOARD_F_CPU - (div) * (OBSCTL_UBRR_FOR(div) + 1) * OBSCTL_BAUD \
       : (div) * (OBSCTL_UBRR_FOR(div) + 1) * OBSCTL_BAUD - OBSCTL_BOARD_F_CPU)
/* error <= tol %  <=>  |f - div (ubrr+1) baud| * 100 <= tol * div (ubrr+1) baud */
#define OBSCTL_BAUD_OK(div) \
  (OBSCTL_BOARD_F_CPU >= (div) * OBSCTL_BAUD && OBSCTL_UBRR_FOR(div) <= 4095 && \
   OBSCTL_BAUD_ERR_NUM(div) * 100 <= OBSCTL_BOARD_BAUD_TOLERANCE_PERCENT * (div) * (OBSCTL_UBRR_FOR(div) + 1) * OBSCTL_BAUD)
#if OBSCTL_BAUD_OK(16) && (!OBSCTL_BAUD_OK(8) || OBSCTL_BAUD_ERR_NUM(16) * 2 <= OBSCTL_BAUD_ERR_NUM(8))
#define OBSCTL_UART_U2X 0
#define OBSCTL_UART_UBRR OBSCTL_UBRR_FOR(16)
#elif OBSCTL_BAUD_OK(8)
#define OBSCTL_UART_U2X 1
#define OBSCTL_UART_UBRR OBSCTL_UBRR_FOR(8)
#else
#error "OBSCTL_BAUD is more than OBSCTL_BOARD_BAUD_TOLERANCE_PERCENT off at this clock (115200 at 16 MHz: -3.5 % or +2.1 %)"
#endif

/* ---- PWM: Timer0 and Timer2 only, never the tick's timer. */
#define OBSCTL_PWM_PIN_BAD(pin) \
  (OBSCTL_BOARD_PIN_TIMER(pin) == OBSCTL_BOARD_TICK_TIMER || OBSCTL_BOARD_PIN_TIMER(pin) > 2)
#if OBSCTL_PWM_COUNT > 4
#error "at most 4 PWM outputs: D6, D5 (Timer0) and D11, D3 (Timer2)"
#endif
#if OBSCTL_PWM_COUNT > 0 && OBSCTL_PWM_PIN_BAD(OBSCTL_PWM_PIN_0)
#error "PWM output 1 is on the tick's timer (Timer1: D9, D10): use D6, D5, D11 or D3"
#endif
#if OBSCTL_PWM_COUNT > 1 && OBSCTL_PWM_PIN_BAD(OBSCTL_PWM_PIN_1)
#error "PWM output 2 is on the tick's timer (Timer1: D9, D10): use D6, D5, D11 or D3"
#endif
#if OBSCTL_PWM_COUNT > 2 && OBSCTL_PWM_PIN_BAD(OBSCTL_PWM_PIN_2)
#error "PWM output 3 is on the tick's timer (Timer1: D9, D10): use D6, D5, D11 or D3"
#endif
#if OBSCTL_PWM_COUNT > 3 && OBSCTL_PWM_PIN_BAD(OBSCTL_PWM_PIN_3)
#error "PWM output 4 is on the tick's timer (Timer1: D9, D10): use D6, D5, D11 or D3"
#endif

#if OBSCTL_BOARD_PWM_PRESCALER == 1
#define OBSCTL_PWM_CS_BITS 1u
#elif OBSCTL_BOARD_PWM_PRESCALER == 8
#define OBSCTL_PWM_CS_BITS 2u
#else
#error "OBSCTL_BOARD_PWM_PRESCALER: 1 or 8 (the two Timer0 and Timer2 share)"
#endif

#endif
