/* avr-libc's <avr/io.h> for the firmware's modules compiled on the host (the fuzz target
   of the command handler): the registers the firmware's headers name, as plain bytes that
   nothing reads. */
#ifndef OBSCTL_HOST_AVR_IO_H
#define OBSCTL_HOST_AVR_IO_H

#include <stdint.h>

extern volatile uint8_t obsctl_host_ucsr0b;
#define UCSR0B obsctl_host_ucsr0b
#define RXCIE0 7

#endif
