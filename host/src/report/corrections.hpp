// The corrections obsctl makes to the paper's LMIs, one line each, every number measured by
// this run (the design, the audit and the sweep).
#pragma once

#include "report/design_claims.hpp"
#include "report/paper_claims.hpp"
#include "report/section.hpp"
#include "sweep/sweep.hpp"

namespace obsctl::report {

Section correctionsSection(const DesignFacts& design, const sweep::SweepResult& table, const PaperClaims& paper);

}  // namespace obsctl::report
