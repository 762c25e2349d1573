// The paper's noise scenarios (DESIGN.md section 3) by name and index, as the generated
// header numbers them (OBSCTL_SCENARIO_*), with the continuous-time parameters the
// --continuous integration needs. The numbers repeat io/header_writer.cpp's table, which
// is private to the header writer; tests/host/reference checks that they agree.
#pragma once

#include <string>
#include <vector>

namespace obsctl::reference {

struct Scenario {
  std::string name;
  double amplitude = 0.0;  // relative to the signal
  bool onF = false;        // f is multiplied by the same factor as y
  double f0 = 0.0, f1 = 0.0;  // Hz; a linear sweep when they differ
  double sweepSeconds = 10.0;  // length of one sweep, then it starts again
};

// clean, sine140, sine240, sweep: the index is OBSCTL_SCENARIO_*.
const std::vector<Scenario>& scenarios();

// Index of a scenario name; throws InputError listing the names.
int scenarioIndex(const std::string& name);

}  // namespace obsctl::reference
