// What a run needs from the firmware's generated obsctl_gains.h: the loop rate (for t), and
// which signal each PWM pin carries with its value range (to name and scale the pin columns).
// Only the generator's own #define lines are read; the header is not compiled.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace obsctl::run {

struct PwmChannel {
  std::string pin;     // "D6"
  std::string signal;  // "x1", "xhat3", "u1", "y2"
  double atDuty0 = 0.0;    // signal value at duty register 0
  double atDuty255 = 0.0;  // signal value at duty register 255
};

struct GainsHeader {
  std::string path;
  std::map<std::string, std::string> defines;
  std::vector<PwmChannel> pwm;
  std::optional<long> integer(const std::string& name) const;
};

// Throws InputError naming the file and the define when the header is malformed.
GainsHeader readGainsHeader(const std::string& path);

// gen/obsctl_gains.h next to the ELF (the CMake build's layout), if it exists.
std::optional<std::string> headerBesideElf(const std::string& elfPath);

}  // namespace obsctl::run
