// The main job's firmware stage: the ELF's own gains (gen/gains.json and gen/obsctl_gains.h
// beside it, the contract), the host reference compiled once per precision, then per
// scenario the simavr run, the comparisons and the plots in OUT/<scenario>/.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "demo/scenario_run.hpp"

namespace obsctl::demo {

struct FirmwareStageOptions {
  std::string specPath;
  std::string elf;
  std::string outDir;
  std::string synthHeader;  // the demo's own obsctl_gains.h, empty when synthesis failed
  double seconds = 10.0;
};

struct FirmwareStage {
  std::vector<ScenarioResult> scenarios;
  bool sameGainsAsSynth = false;  // the firmware's header is byte for byte the demo's
  bool clean() const;             // every run clean
};

// Progress lines go to out. Throws InputError (missing ELF, gains, bad --seconds),
// PlotError (gnuplot missing or failing), run::RunFailure, reference::CompileError.
FirmwareStage runFirmwareStage(const FirmwareStageOptions& options, std::ostream& out);

}  // namespace obsctl::demo
