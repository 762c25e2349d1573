/* Tells simavr the MCU and clock (it reads them from the ELF's .mmcu section), so
   `simavr file.elf` needs no -m/-f. The HEX for a real board is made from .text and
   .data only, so the section never reaches the chip. */
#ifdef OBSCTL_FW_SIMAVR_SECTION
#include <avr_mcu_section.h>

#include "obsctl_fw_config.h"

#define OBSCTL_STR2(x) #x
#define OBSCTL_STR(x) OBSCTL_STR2(x)
AVR_MCU(OBSCTL_BOARD_F_CPU, OBSCTL_STR(OBSCTL_BOARD_MCU));
#else
/* ISO C wants a translation unit to declare something. */
typedef int obsctl_mcu_section_unused;
#endif
