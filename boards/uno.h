/*
  uno.h - Arduino Uno (ATmega328P, 16 MHz, ATmega16U2 USB-serial)

  Every pin and timer the firmware uses is named in the board header (Grbl's cpu_map.h idea:
  one map per board); what every 16 MHz ATmega328P Arduino shares is in atmega328p_arduino.h,
  what sets this board apart (its bootloader) is here.
*/
#ifndef OBSCTL_BOARD_H
#define OBSCTL_BOARD_H

#define OBSCTL_BOARD_NAME "uno"
/* 32 KiB less the 512-byte optiboot bootloader. */
#define OBSCTL_BOARD_FLASH_BYTES 32256
/* avrdude: optiboot talks at 115200 baud. */
#define OBSCTL_BOARD_AVRDUDE_BAUD 115200

#include "atmega328p_arduino.h"

#endif
