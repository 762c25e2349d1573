// The length of a run: --seconds, checked the same way by every command that runs the loop
// (simulate, hil, simavr, demo, report), and the number of loop steps it makes.
#pragma once

#include <cstdint>

namespace obsctl {

// Throws InputError on --seconds unless 0 < seconds <= limits::kMaxSimulatedSeconds.
void checkSeconds(double seconds);

// round(seconds * rateHz) after checkSeconds; throws InputError on --seconds when that is
// not 1 .. limits::kMaxSteps.
std::uint32_t stepsFor(double seconds, double rateHz);

}  // namespace obsctl
