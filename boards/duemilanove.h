/*
  duemilanove.h - Arduino Duemilanove (ATmega328P, 16 MHz, FT232RL USB-serial)

  Every pin and timer the firmware uses is named in the board header (Grbl's cpu_map.h idea:
  one map per board); what every 16 MHz ATmega328P Arduino shares is in atmega328p_arduino.h,
  what sets this board apart (its bootloader) is here.
*/
#ifndef OBSCTL_BOARD_H
#define OBSCTL_BOARD_H

#define OBSCTL_BOARD_NAME "duemilanove"
/* 32 KiB less the 2 KiB bootloader. */
#define OBSCTL_BOARD_FLASH_BYTES 30720
/* avrdude: the Duemilanove's bootloader talks at 57600 baud. */
#define OBSCTL_BOARD_AVRDUDE_BAUD 57600

#include "atmega328p_arduino.h"

#endif
