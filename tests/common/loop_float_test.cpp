// common/loop in float, as on the chip (table sin): one step within float rounding of
// the hand-written reference; outputs within the table sin's error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

extern "C" {
#include "obsctl_loop.h"
}

#define LOOP_SUITE LoopFloat
#define TOL_X 2e-6
#define TOL_Y 2e-4  // two table sines (output and noise), 7.6e-5 each, times 1 + a
#include "loop_test_body.inc"
