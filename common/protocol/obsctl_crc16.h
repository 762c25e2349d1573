/*
  obsctl_crc16.h - frame check sequence of the obsctl wire protocol

  CRC-16/MCRF4XX: poly 0x1021 reflected (0x8408), init 0xFFFF, refin/refout,
  xorout 0x0000; check("123456789") = 0x6F91, residue 0x0000.

  This is exactly avr-libc's _crc_ccitt_update() started from 0xFFFF, so the
  firmware gets the 17-instruction inline routine and the host a bitwise
  version that the tests prove equal. Chosen over _crc_xmodem_update because it
  is the shorter routine (17 instructions against 24, and it runs for every
  byte sent), it shifts LSB first like the UART, and a reflected CRC appended
  little-endian (as the frame does) leaves a zero residue over frame+CRC.
  Init 0xFFFF, not 0, so leading zero bytes still change the CRC.
*/
#ifndef OBSCTL_CRC16_H
#define OBSCTL_CRC16_H

#include <stddef.h>
#include <stdint.h>

#ifdef __AVR__
#include <util/crc16.h>
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define OBSCTL_CRC16_INIT  0xFFFFu
#define OBSCTL_CRC16_CHECK 0x6F91u /* catalogue check value over "123456789" */

/* One byte; start a new CRC from OBSCTL_CRC16_INIT. Inline because the
   framing loop runs it for every byte sent, and a call per byte would cost
   the AVR more than the CRC itself. */
static inline uint16_t obsctl_crc16_update(uint16_t crc, uint8_t byte)
{
#ifdef __AVR__
  return _crc_ccitt_update(crc, byte);
#else
  /* Deliberately not avr-libc's nibble formula: the tests compare this against
     that formula for every (crc, byte) pair, which is only a check if the two
     are written differently. */
  uint8_t i;
  crc = (uint16_t)(crc ^ byte);
  for (i = 0; i < 8u; i++) {
    if (crc & 1u) {
      crc = (uint16_t)((crc >> 1) ^ 0x8408u);
    } else {
      crc = (uint16_t)(crc >> 1);
    }
  }
  return crc;
#endif
}

/* Continue crc over len bytes. */
uint16_t obsctl_crc16_update_block(uint16_t crc, const uint8_t *data, size_t len);

/* Complete CRC of a buffer (init applied). */
uint16_t obsctl_crc16(const uint8_t *data, size_t len);

#ifdef __cplusplus
}
#endif

#endif
