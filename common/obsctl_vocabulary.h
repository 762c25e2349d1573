/* The names obsctl's generated header spells its choices in, and that handwritten C
   (the firmware, the loop, the host drivers) switches on. Written here once, by hand:
   the generator (host/src/codegen) prints these values from this file, and the firmware
   and the loop include it before obsctl_gains.h. The generated header repeats the
   definitions so that it stays a complete description on its own; a repeated macro must
   be token for token the same in C, so any difference is a compile error. */
#ifndef OBSCTL_VOCABULARY_H
#define OBSCTL_VOCABULARY_H

/* OBSCTL_INTEGRATOR: firmware.integrator. */
#define OBSCTL_INTEGRATOR_EULER 0
#define OBSCTL_INTEGRATOR_RK4 1

/* OBSCTL_ARITHMETIC: which step the loop runs (firmware.arithmetic). */
#define OBSCTL_ARITHMETIC_FLOAT 0
#define OBSCTL_ARITHMETIC_FIXED 1

/* The noise scenarios, by index (the generated OBSCTL_NOISE_SCENARIOS table, SET_SCENARIO's
   argument); OBSCTL_SCENARIO_NAMES spells them in the same order, as spec files and the
   command line do. */
#define OBSCTL_SCENARIO_CLEAN 0
#define OBSCTL_SCENARIO_SINE140 1
#define OBSCTL_SCENARIO_SINE240 2
#define OBSCTL_SCENARIO_SWEEP 3
#define OBSCTL_SCENARIO_NAMES {"clean", "sine140", "sine240", "sweep"}
#define OBSCTL_SCENARIO_NAME_COUNT 4

/* What a PWM channel outputs (OBSCTL_PWM_CHANNELS' second field). */
#define OBSCTL_SIGNAL_X 0
#define OBSCTL_SIGNAL_XHAT 1
#define OBSCTL_SIGNAL_U 2
#define OBSCTL_SIGNAL_Y 3

#endif /* OBSCTL_VOCABULARY_H */
