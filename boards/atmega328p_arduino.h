/*
  atmega328p_arduino.h - what the Arduino boards built on the ATmega328P at 16 MHz share

  The including board header names the board, its bootloader's flash size and avrdude's baud;
  the chip, its clock, its RAM, the tick timer and the PWM pins are the same on every such board.
  Makefile.avr reads the OBSCTL_BOARD_* numbers as the preprocessor sees the board header, so
  they may stand in either file.
*/
#ifndef OBSCTL_ATMEGA328P_ARDUINO_H
#define OBSCTL_ATMEGA328P_ARDUINO_H

#define OBSCTL_BOARD_MCU atmega328p
#define OBSCTL_BOARD_F_CPU 16000000UL
/* 2 KiB of SRAM; static data may take 1.5 KiB, the rest is the stack's. */
#define OBSCTL_BOARD_RAM_BYTES 2048
#define OBSCTL_BOARD_STATIC_RAM_BYTES 1536

/* The USB-serial bridge makes 1 Mbaud exactly from 16 MHz (UBRR0 = 0, U2X0 = 0); the spec picks
   the baud, obsctl_fw_config.h refuses one this clock cannot make within 2 %. */
#define OBSCTL_BOARD_BAUD_TOLERANCE_PERCENT 2

/* The loop tick: Timer1 (16 bit) in CTC mode on compare A. */
#define OBSCTL_BOARD_TICK_TIMER 1

/* PWM pins as the spec names them: the value is timer * 2 + channel (A = 0, B = 1),
   so the timer of a pin is (pin >> 1). */
#define OBSCTL_PIN_D6 0  /* OC0A, PD6 */
#define OBSCTL_PIN_D5 1  /* OC0B, PD5 */
#define OBSCTL_PIN_D9 2  /* OC1A, PB1: Timer1, taken by the tick */
#define OBSCTL_PIN_D10 3 /* OC1B, PB2: Timer1, taken by the tick */
#define OBSCTL_PIN_D11 4 /* OC2A, PB3 */
#define OBSCTL_PIN_D3 5  /* OC2B, PD3 */
#define OBSCTL_BOARD_PIN_TIMER(pin) ((pin) >> 1)

/* Fast PWM clock: no prescaler, 62.5 kHz carrier, far above the RC filter's
   1.24 Hz cut-off (3.9 kOhm, 33 uF), so the ripple it passes is negligible. */
#define OBSCTL_BOARD_PWM_PRESCALER 1

#endif
