// One scenario of the main job: the firmware ELF under simavr (SET_SCENARIO, RESET, START,
// streaming at the default decimation), the host reference in double and float for the same
// spec and gains, the CSVs written to DIR/<scenario>/, and the two comparisons.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "reference/discrete_reference.hpp"
#include "run/summary.hpp"
#include "spec/spec.hpp"

namespace obsctl::demo {

struct ScenarioOptions {
  std::string elf;
  std::string firmwarePath;  // the firmware's gen/firmware.json
  double seconds = 10.0;   // simulated, for the firmware and the reference
};

struct ScenarioResult {
  std::string name;  // "sine140"
  std::string dir;   // where its files are
  run::RunSummary firmware;
  std::size_t firmwareRows = 0;
  // firmware vs the float reference, over the steps both have
  std::size_t matchedFloat = 0;
  bool bitIdentical = false;
  double maxAbsVsFloat = 0.0;
  // firmware vs the double reference: the signal with the largest error relative to its peak
  std::string worstSignal;
  double worstRelative = 0.0;
  std::vector<std::pair<std::string, std::string>> pins;  // (pin, signal it carries), as pins.csv names them
  std::vector<std::string> plots;  // PNG file names in dir, filled by the plotting stage
  bool clean() const;  // no crash, corrupt frame, sequence gap or overrun
};

// Throws InputError for a bad option, run::RunFailure when the firmware does not answer,
// std::runtime_error when a file cannot be written.
ScenarioResult runScenario(const Spec& spec, int scenario, const ScenarioOptions& options,
                           const reference::DiscreteReference& refDouble,
                           const reference::DiscreteReference& refFloat, const std::string& dir);

}  // namespace obsctl::demo
