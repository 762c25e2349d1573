// The limits obsctl puts on its input, in one place: docs/input-promise.md lists them and
// the hostile-input suite (tests/host/cli/hostile) drives the command line past each one.
#pragma once

#include <cstddef>

namespace obsctl::limits {

// Every number of a spec or gains file, in magnitude. Products and squares of such numbers
// (the LMIs, the exact check, the header's folded constants) stay finite doubles.
constexpr double kMaxMagnitude = 1e9;
// Nesting of parentheses, function calls and signs in one expression: GiNaC's parser and
// every pass over the tree recurse once per level.
constexpr int kMaxExpressionDepth = 64;
// Characters in one expression.
constexpr std::size_t kMaxExpressionLength = 10000;
// Input files read whole: the spec, a gains file, a generated header.
constexpr std::size_t kMaxSpecBytes = 1u << 20;
// An Intel HEX file (obsctl board's bootloader): some 2.8 characters a byte, so the
// largest AVR flash (256 KiB) fits four times over.
constexpr std::size_t kMaxHexBytes = std::size_t{4} << 20;
// A trajectory CSV (obsctl compare, the timing CSV of a HIL replay).
constexpr std::size_t kMaxCsvBytes = std::size_t{1} << 30;
// A firmware ELF (an ATmega328P image is some 30 kB; with symbols and debug info a few MB).
constexpr std::size_t kMaxElfBytes = std::size_t{64} << 20;
// firmware.rate_hz: the host references hold every step of a scenario in memory (sizing a
// fixed-point header runs 10 s of each), and a 16 MHz AVR runs the loop at a few kHz at most.
constexpr double kMaxRateHz = 20000;
// firmware.baud: F_CPU / 8 of a 16 MHz AVR is the fastest its UART runs.
constexpr double kMaxBaud = 2000000;
// --seconds of a simulated run (simavr, simulate, hil, demo, report).
constexpr double kMaxSimulatedSeconds = 3600;
// Loop steps of one host run (simulate, hil, the demo's references): each may be a row in
// memory. An hour at 1 kHz fits.
constexpr double kMaxSteps = 4000000;
// Rows of the pins CSV per pin (--seconds / --pins-interval).
constexpr double kMaxPinRows = 1e7;

}  // namespace obsctl::limits
