// The paper's noise scenarios (docs/method.md, The sampled loop and noise), the one table of them: the generated
// header turns it into the firmware's phase increments (codegen/header_writer.cpp), the
// continuous reference into signals (reference/noise_signal.hpp). The index is
// OBSCTL_SCENARIO_* and the names are OBSCTL_SCENARIO_NAMES, both of common/obsctl_vocabulary.h.
#pragma once

#include <string>
#include <vector>

namespace obsctl {

struct NoiseScenario {
  std::string name;
  double amplitude = 0.0;  // relative to the signal
  bool onF = false;        // f is multiplied by the same factor as y
  double f0 = 0.0, f1 = 0.0;  // Hz; a linear sweep when they differ
  double sweepSeconds = 10.0;  // length of one sweep, then it starts again
};

// clean, sine140, sine240, sweep: the index is OBSCTL_SCENARIO_*.
const std::vector<NoiseScenario>& noiseScenarios();

// The names alone, in index order (OBSCTL_SCENARIO_NAMES), and joined by sep.
const std::vector<std::string>& noiseScenarioNames();
std::string noiseScenarioNameList(const std::string& sep);

struct Spec;
// The table with the spec's noiseAmplitudes in place of the table's amplitudes.
std::vector<NoiseScenario> noiseScenarios(const Spec& spec);

// Index of a scenario name; throws InputError listing the names.
int noiseScenarioIndex(const std::string& name);

}  // namespace obsctl
