// Synthesis followed by the exact certificate: what `obsctl synth` and the main job run.
#pragma once

#include <string>
#include <vector>

#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "synth/synthesis.hpp"
#include "verify/certificate.hpp"

namespace obsctl::pipeline {

struct DesignRun {
  synth::Synthesis design;
  verify::Certificate augmented;   // the claim that matters: the closed loop with the observer
  verify::Certificate controller;  // state feedback alone, with step 1's W^-1
  double strictnessUsed = 0.0;     // eps of the last solve
  std::vector<std::string> notes;  // what was retried and why
  bool certified() const { return design.solved() && augmented.certified; }
};

// A solver meets "<= -eps I" with a margin of about eps, absolute; the exact check asks for
// a margin relative to each block's size. When a solve succeeds but only that relative
// margin falls short, the solve is repeated with eps raised in proportion (at most three
// times): the LMI is then genuinely stricter, and nothing in the check is relaxed.
DesignRun designAndCertify(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                           const solver::SdpOptions& options);

}  // namespace obsctl::pipeline
