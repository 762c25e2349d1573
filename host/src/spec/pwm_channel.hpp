// One PWM output of the firmware: which signal a pin shows and how it is scaled. Its own
// header so that readers of a firmware build's map (the scope) need not pull in Eigen.
#pragma once

#include <string>

namespace obsctl {

struct PwmChannel {
  std::string pin;     // board pin name, e.g. "D6"
  std::string signal;  // x1.., xhat1.., u1.., y1..
  double min = 0.0;    // signal value mapped to duty 0
  double max = 1.0;    // signal value mapped to duty 255
};

}  // namespace obsctl
