#pragma once

// Documented in README.md, "Exit codes".
namespace obsctl::exit_code {
constexpr int ok = 0;
constexpr int internal = 1;       // a bug or an environment failure (cannot write, solver crashed)
constexpr int badInput = 2;       // the spec, the gains file or the command line is wrong
constexpr int notCertified = 3;   // infeasible, or a certificate that does not verify
}  // namespace obsctl::exit_code
