// `obsctl report`: the paper's claims beside what obsctl measures, as one markdown file and
// its figures. Every number is computed by the run, except the paper's own, which are
// quotations from specs/paper_claims.toml.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "solver/sdp.hpp"

namespace obsctl::report {

struct ReportOptions {
  std::string outDir = "docs";
  std::string claimsPath = "specs/paper_claims.toml";
  std::string designSpec = "specs/flexible_joint.toml";
  std::string tableSpec = "specs/table1.toml";
  std::string elf = "build/firmware/obsctl_fw.elf";
  double seconds = 10.0;       // simulated, per scenario (simavr and references) and for the audit run
  std::vector<double> values;  // gamma values of Table I; empty: the example's gamma and the paper's
  bool verbose = false;
};

struct ReportFiles {
  std::string markdown;              // DIR/paper-reproduction.md
  std::vector<std::string> figures;  // DIR/paper-reproduction/*.png
};

// The command line that reproduces a run with these options.
std::string commandLine(const ReportOptions& options);

// Runs everything, then writes the figures and the markdown (nothing when a stage fails or
// a claim lacks its value). Progress goes to log. Throws InputError (exit 2),
// MissingMeasurement and anything a stage throws (exit 1).
ReportFiles generateReport(const ReportOptions& options, std::ostream& log);

}  // namespace obsctl::report
