/* Where the sine table lives: flash on the AVR (read with lpm), plain const on the host. */
#ifndef OBSCTL_SIN_TABLE_ROM_H
#define OBSCTL_SIN_TABLE_ROM_H

#include "obsctl_sin_table.h"

#ifdef __AVR__
#include <avr/pgmspace.h>
#define OBSCTL_ROM PROGMEM
#define OBSCTL_ROM_FLOAT(p) pgm_read_float(p)
#else
#define OBSCTL_ROM
#define OBSCTL_ROM_FLOAT(p) (*(p))
#endif

extern const float obsctl_sin_ctab[OBSCTL_SIN_TABLE_SIZE] OBSCTL_ROM;
extern const float obsctl_sin_dtab[OBSCTL_SIN_TABLE_SIZE] OBSCTL_ROM;

#endif
