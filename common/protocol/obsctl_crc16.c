/*
  obsctl_crc16.c - CRC-16/MCRF4XX (see obsctl_crc16.h)
*/
#include "obsctl_crc16.h"

uint16_t obsctl_crc16_update_block(uint16_t crc, const uint8_t *data, size_t len)
{
  while (len--) {
    crc = obsctl_crc16_update(crc, *data++);
  }
  return crc;
}

uint16_t obsctl_crc16(const uint8_t *data, size_t len)
{
  return obsctl_crc16_update_block(OBSCTL_CRC16_INIT, data, len);
}
