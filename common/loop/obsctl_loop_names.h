/* The loop library is built twice on the host (float and double) and both may be
   linked into one program, so every external name carries the number type. Code uses
   the plain names; these macros add the suffix. */
#ifndef OBSCTL_LOOP_NAMES_H
#define OBSCTL_LOOP_NAMES_H

/* The fixed-point step (obsctl_loop_fixed.c) when the header asks for it and the build
   is not the double reference. */
#if !defined(OBSCTL_REAL_DOUBLE) && defined(OBSCTL_ARITHMETIC) && OBSCTL_ARITHMETIC == OBSCTL_ARITHMETIC_FIXED
#define OBSCTL_LOOP_FIXED 1
#else
#define OBSCTL_LOOP_FIXED 0
#endif

#if defined(OBSCTL_REAL_DOUBLE)
#define OBSCTL_LOOP_NAME(name) name##_double
#elif OBSCTL_LOOP_FIXED
#define OBSCTL_LOOP_NAME(name) name##_fixed
#else
#define OBSCTL_LOOP_NAME(name) name##_float
#endif

#define obsctl_loop_t              OBSCTL_LOOP_NAME(obsctl_loop_t)
#define obsctl_loop_record_t       OBSCTL_LOOP_NAME(obsctl_loop_record_t)
#define obsctl_loop_init           OBSCTL_LOOP_NAME(obsctl_loop_init)
#define obsctl_loop_reset          OBSCTL_LOOP_NAME(obsctl_loop_reset)
#define obsctl_loop_set_scenario   OBSCTL_LOOP_NAME(obsctl_loop_set_scenario)
#define obsctl_loop_step           OBSCTL_LOOP_NAME(obsctl_loop_step)
#define obsctl_loop_state          OBSCTL_LOOP_NAME(obsctl_loop_state)
#define obsctl_loop_value          OBSCTL_LOOP_NAME(obsctl_loop_value)
#define obsctl_loop_field          OBSCTL_LOOP_NAME(obsctl_loop_field)
#define obsctl_loop_frac           OBSCTL_LOOP_NAME(obsctl_loop_frac)
#define obsctl_loop_now            OBSCTL_LOOP_NAME(obsctl_loop_now)
#define obsctl_loop_after          OBSCTL_LOOP_NAME(obsctl_loop_after)
#define obsctl_loop_advance        OBSCTL_LOOP_NAME(obsctl_loop_advance)
#define obsctl_loop_hold           OBSCTL_LOOP_NAME(obsctl_loop_hold)
#define obsctl_loop_release        OBSCTL_LOOP_NAME(obsctl_loop_release)
#define obsctl_noise_t             OBSCTL_LOOP_NAME(obsctl_noise_t)
#define obsctl_noise_params_t      OBSCTL_LOOP_NAME(obsctl_noise_params_t)
#define obsctl_noise_start         OBSCTL_LOOP_NAME(obsctl_noise_start)
#define obsctl_noise_sine          OBSCTL_LOOP_NAME(obsctl_noise_sine)
#define obsctl_noise_advance       OBSCTL_LOOP_NAME(obsctl_noise_advance)
#define obsctl_noise_amplitude     OBSCTL_LOOP_NAME(obsctl_noise_amplitude)
#define obsctl_noise_on_f          OBSCTL_LOOP_NAME(obsctl_noise_on_f)

#endif
