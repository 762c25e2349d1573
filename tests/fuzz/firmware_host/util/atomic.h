/* avr-libc's <util/atomic.h> for the firmware's modules compiled on the host (the fuzz
   target of the command handler): one thread and no interrupts there, so a block only
   has to run once. */
#ifndef OBSCTL_HOST_UTIL_ATOMIC_H
#define OBSCTL_HOST_UTIL_ATOMIC_H

#define ATOMIC_RESTORESTATE
#define ATOMIC_BLOCK(type) for (int obsctl_atomic_once = 1; obsctl_atomic_once; obsctl_atomic_once = 0)

#endif
