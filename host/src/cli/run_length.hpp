// The number of loop steps a command runs: --seconds at the spec's rate, shared by the
// commands that run the loop (simulate, hil) so they refuse the same lengths the same way.
#pragma once

#include <cstdint>

namespace obsctl::cli {

// round(seconds * rateHz); throws InputError on --seconds when that is not 1 .. 2^32-1.
std::uint32_t stepsFor(double seconds, double rateHz);

}  // namespace obsctl::cli
