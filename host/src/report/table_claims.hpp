// Table I: the paper's letters beside the sweep of specs/table1.toml (sweep/sweep.hpp) over
// gamma, with every baseline.
#pragma once

#include <string>
#include <vector>

#include "report/paper_claims.hpp"
#include "report/section.hpp"
#include "solver/sdp.hpp"
#include "sweep/sweep.hpp"

namespace obsctl::report {

// Progress lines (one per value) go to log.
sweep::SweepResult measureTable(const std::string& specPath, const std::vector<double>& values,
                                const solver::SdpSolver& solver, const solver::SdpOptions& options, std::ostream& log);

Section tableSection(const sweep::SweepResult& result, const PaperClaims& paper);

// The outcome of method/step at one point; nullptr when the sweep has no such row.
const sweep::MethodOutcome* findOutcome(const sweep::SweepPoint& point, const std::string& method, const std::string& step);

}  // namespace obsctl::report
