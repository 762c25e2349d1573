// The pins CSV: t, then for each PWM pin <label>_duty (last complete period), <label>_value
// (that duty mapped back to the signal through firmware.json's range, when known) and <label>_v
// (the RC filter's output in volts).
#pragma once

#include <string>
#include <vector>

#include "run/firmware_run.hpp"

namespace obsctl::run {

// The signal value a measured duty stands for: fast PWM with OCR = d is high for d + 1 of
// 256 counts, and d = 0 disconnects the pin (duty 0).
double signalFromDuty(const PwmChannel& channel, double duty);

// Atomic; throws std::runtime_error.
void writePinsCsv(const std::string& path, const std::vector<PinSeries>& pins);

}  // namespace obsctl::run
