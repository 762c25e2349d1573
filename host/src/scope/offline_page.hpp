// obsctl plot: one self-contained HTML file with a run's rows, Chart.js and the page's code
// inlined, showing the live scope's views. The same inputs give the same bytes: no dates,
// no paths beyond the name given, and a banner with the hash of every input.
#pragma once

#include <string>

#include "scope/page_data.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::scope {

struct OfflineInputs {
  std::string name;          // shown in the title: the CSV's file name
  trajectory::Trajectory run;
  double rateHz = 0.0;       // the loop's; 0: from the rows' step and t
  PwmModel pwm;
  std::string chartJs;       // Chart.js's text (readChartJs)
  std::string inputsDigest;  // sha256 of the input files' bytes
};

// The loop rate the rows imply (step / t of the last row with t > 0); 0 when none has.
double rateFromRows(const trajectory::Trajectory& run);

std::string offlinePage(const OfflineInputs& in);

}  // namespace obsctl::scope
