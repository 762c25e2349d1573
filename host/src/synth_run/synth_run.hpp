// obsctl synth below the command line: the stages in their one order, each a call into the
// module that owns it (docs/architecture.md, "Host modules"): the design and its exact
// certificate (pipeline), the noise observer (bounds), the sampled-data certificate
// (sampled_check), the firmware build (codegen), the bounds of the loop the chip runs
// (bounds), then gains.json, obsctl_gains.h and firmware.json written together (io, util).
// A stage that refuses the design stops the run before anything is written. Every caller
// (obsctl synth, obsctl demo, bench/synth_phases) runs this one sequence.
#pragma once

#include <Eigen/Dense>
#include <iosfwd>
#include <string>
#include <vector>

#include "spec/spec_edits.hpp"
#include "util/phase_clock.hpp"

namespace obsctl::synth_run {

struct SynthRequest {
  std::string specPath;
  std::string outDir;
  std::vector<SpecEdit> edits;  // with any, the edited spec is written beside the outputs as spec.toml
  bool verbose = false;         // the solver's log, every vertex of each certificate
};

enum class SynthStatus {
  written,       // certified; the files are in outDir
  notCertified,  // a stage refused the design; nothing written
  internal,      // the reference that sizes the fixed-point formats did not build; nothing written
};

struct SynthResult {
  SynthStatus status = SynthStatus::internal;
  std::string refusal;  // not written: one line, the spec's path first, saying why
  // The design, once written (what the main job's summary repeats).
  Eigen::MatrixXd K, L;
  double costBound = 0.0;
  double minRelativeMargin = 0.0;
  int vertices = 0;
  std::vector<util::PhaseTime> phases;  // where the time went (bench/synth_phases.cpp)
};

// Each stage's text goes to out as the stage ends (synth_run/synth_text.hpp). Throws
// InputError for bad input (the spec, its edits, a key the design cannot honour) and
// std::runtime_error when the output directory or a file cannot be made.
SynthResult synthesize(const SynthRequest& request, std::ostream& out);

}  // namespace obsctl::synth_run
