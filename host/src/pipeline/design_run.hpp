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
  double strictnessUsed = 0.0;     // eps of the solves (the spec's)
  std::vector<std::string> notes;  // what was retried and why
  // "vertices" (a block per vertex) or "d-scaling" (relax/relaxed_lmis.hpp), and why.
  std::string relaxation = "vertices";
  std::string relaxationReason;
  Eigen::VectorXd multiplierController, multiplierAugmented;  // d-scaling only, original coordinates
  int solves = 0;  // LMI solves run, retries included
  bool certified() const { return design.solved() && augmented.certified; }
};

// A solver meets "<= -eps I" with a margin of about eps, absolute and in its own (scaled)
// coordinates; the exact check asks for a margin relative to each block's size in the
// original coordinates, and a scaled solve's eps maps back to something arbitrarily small.
// So when a certificate falls short, that step is solved once more for the margin in the
// original coordinates, with the cost capped at twice the solve's V(0) (design_run.cpp,
// certifyOrCentre): every step is solved at most twice, nothing in the check is relaxed,
// and the spec's eps is never raised. Above the relaxation threshold the D-scaled design
// (relax/) runs instead.
DesignRun designAndCertify(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                           const solver::SdpOptions& options);

// design.loop = "sampled": steps 1 and 2 for the Euler loop at the spec's rate
// (sampled/discrete_design.hpp), shaped like designAndCertify's run; its continuous
// certificate is searched for with the same gains and reported beside the sampled one,
// which is the claim this design makes.
DesignRun designForRate(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                        const solver::SdpOptions& options);

}  // namespace obsctl::pipeline
