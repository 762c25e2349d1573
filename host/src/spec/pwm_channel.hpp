// One PWM output of the firmware: which signal a pin shows and how it is scaled, and the RC
// filter that turns the pin into a voltage. Their own header so that readers of a firmware
// build's map (the scope) need not pull in Eigen, nor link the simulator that runs the
// filter on a pin's edges (run/rc_filter.hpp).
#pragma once

#include <string>

namespace obsctl {

struct PwmChannel {
  std::string pin;     // board pin name, e.g. "D6"
  std::string signal;  // x1.., xhat1.., u1.., y1..
  double min = 0.0;    // signal value mapped to duty 0
  double max = 1.0;    // signal value mapped to duty 255
};

struct RcParams {
  double resistanceOhm = 3.9e3;  // the paper's filter
  double capacitanceF = 33e-6;
  double vHigh = 5.0;            // the AVR's supply
  double v0 = 0.0;               // capacitor voltage at the start
  double tau() const { return resistanceOhm * capacitanceF; }
};

}  // namespace obsctl
