// The paper's noise inside the certificate: for the shipped design, per scenario, whether
// the loop is certified for every noise sequence of the scenario's amplitude, and the
// largest amplitude certified (bounds/loop_analysis.hpp).
#pragma once

#include "report/design_claims.hpp"
#include "report/section.hpp"
#include "solver/sdp.hpp"

namespace obsctl::report {

Section noiseSection(const DesignFacts& design, const solver::SdpSolver& solver, const solver::SdpOptions& options);

}  // namespace obsctl::report
