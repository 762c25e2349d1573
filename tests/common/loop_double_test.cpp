// common/loop in double (the reference): one step within the rounding of the header's
// float constants (dt folded in, 1 + dt a_ii) of the hand-written reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#define OBSCTL_REAL_DOUBLE
extern "C" {
#include "obsctl_loop.h"
}

#define LOOP_SUITE LoopDouble
#define TOL_X 2e-7
#define TOL_Y 1e-5  // the noise phase: the loop's u32 phase against the nominal frequency
#include "loop_test_body.inc"
