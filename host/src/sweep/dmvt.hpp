// The DMVT design of docs/method.md, as `obsctl synth` runs it (designAndCertify),
// with step 1 and step 2 reported separately.
#pragma once

#include <utility>

#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "sweep/outcome.hpp"

namespace obsctl::sweep {

struct DmvtOutcome {
  MethodOutcome step1;  // K, certified with step 1's own Lyapunov matrix W^-1
  MethodOutcome step2;  // L for that K, the augmented certificate
};

DmvtOutcome runDmvt(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                    const solver::SdpOptions& options);

}  // namespace obsctl::sweep
