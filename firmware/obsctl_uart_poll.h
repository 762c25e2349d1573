/*
  obsctl_uart_poll.h - the polled UART's check between two stuffed bytes, for the
  protocol's stuffer (common/protocol/obsctl_protocol.c, OBSCTL_PROTO_STUFF_POLL_HEADER,
  set by Makefile.avr): one flag test when the UART is busy, the poll when it is empty
  and the transmitter is not parked (nothing it may start: obsctl_uart.c).
  Nothing where the data-register-empty interrupt sends (obsctl_uart.h: never both).
*/
#ifndef OBSCTL_UART_POLL_H
#define OBSCTL_UART_POLL_H

#include <avr/io.h>
#include <stdint.h>

#include "obsctl_fw_config.h"

void obsctl_uart_tx_poll(void);
extern volatile uint8_t obsctl_uart_tx_parked;

#if OBSCTL_FW_TX_INTERRUPT
#define OBSCTL_PROTO_STUFF_POLL() ((void)0)
#else
#define OBSCTL_PROTO_STUFF_POLL() \
  do { \
    if ((UCSR0A & (1u << UDRE0)) && !obsctl_uart_tx_parked) { \
      obsctl_uart_tx_poll(); \
    } \
  } while (0)
#endif

#endif
