// The sampled-data verdict on one design, as synth, verify and gains.json report it:
// the certificate at the spec's rate for the solve's gains and for the header's
// constants, and the certified rate range.
#pragma once

#include <string>
#include <vector>

#include "sampled/rate_range.hpp"

namespace obsctl::sampled {

struct SampledVerdict {
  double rateHz = 0.0;
  // Which form proved it: "vertices" (one Schur block per vertex, certifyDiscrete) or
  // "d-scaling" (one LMI and the lemma, certifyDiscreteRelaxed; the multipliers are in
  // solve.multiplier and header.multiplier).
  std::string relaxation = "vertices";
  // Whether the firmware's integrator is the Euler step this certificate is about; when
  // not (RK4), nothing below is claimed and notCovered says why.
  bool covered = false;
  std::string notCovered;
  RateVerdict solve;  // the solve's doubles at rateHz
  // The float header's constants (codegen/header_model.hpp) at rateHz.
  bool headerChecked = false;
  RateVerdict header;
  bool headerSameP = false;  // proven with the P found for the solve's doubles (no solve of its own)
  std::vector<std::string> headerDifferences, headerApproximations;
  std::string arithmeticNote;  // what the check leaves out of the firmware's arithmetic
  RateRange range;             // for the solve's doubles

  bool rateInRange() const { return range.found && rateHz >= range.lowestHz; }
  bool certifiedAtRate() const {
    return covered && solve.certified && (!headerChecked || header.certified) && rateInRange();
  }
};

}  // namespace obsctl::sampled
