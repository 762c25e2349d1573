// What obsctl synth prints of its own stages; the stages of other modules print through
// theirs (pipeline/design_text, sampled_check/sampled_text, bounds/bounds_text).
#pragma once

#include <ostream>
#include <string>

#include "pipeline/design_run.hpp"
#include "polytope/polytope.hpp"
#include "spec/spec.hpp"

namespace obsctl::synth_run {

// The spec's name, dimensions and hash, then its polytope.
void printSpecAndPolytope(std::ostream& out, const Spec& spec, const Polytope& poly);
// The cost weight, how the design ran (loop, scaling, relaxation, retries) and each step.
void printDesign(std::ostream& out, const Spec& spec, const pipeline::DesignRun& run, bool forRate);
// Why the design found no gains: the step that failed and the solver's word.
std::string noGainsReason(const Spec& spec, const synth::Synthesis& design);
// K and L against their bounds, the cost bound of a continuous design, and the continuous
// certificate (every vertex when verbose).
void printGains(std::ostream& out, const Spec& spec, const Polytope& poly, const pipeline::DesignRun& run, bool forRate,
                bool verbose);

}  // namespace obsctl::synth_run
