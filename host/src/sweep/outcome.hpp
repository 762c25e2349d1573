// One cell of a sweep: what a method found at one parameter value, and why.
#pragma once

#include <string>

namespace obsctl::sweep {

// C is only ever an exactly proven certificate. A D is genuine when it rests on a proof of
// infeasibility (the solver's certificate, or an analytic necessary condition that fails);
// anything else (a stuck solver, a solution whose sign could not be proven) is "D?", which
// says nothing about feasibility.
enum class Verdict {
  Certified,        // C
  CertifiedThin,    // C*: every block proven negative definite exactly, but with a relative margin below
                    // the spec's verify_margin: a valid certificate for these exact gains, too thin to
                    // survive rounding them (obsctl synth would not emit them)
  Infeasible,       // D: the solver returned a certificate that the LMI set is empty
  BeyondLimit,      // D: a necessary analytic condition fails
  NumericalFailure, // D?: numerical failure, iteration limit or crash
  NotProven,        // D?: solved, but the exact check did not prove the sign
  NotRun,           // -: a step that needs an earlier one (DMVT step 2 without K)
  NotApplicable,    // n/a: the method does not apply to this plant
};

std::string verdictLetter(Verdict v);  // C, C*, D, D?, -, n/a
bool isFeasible(Verdict v);            // C or C*: a certificate exists, proven exactly
bool isGenuine(Verdict v);             // a D that proves no solution exists

struct MethodOutcome {
  std::string method;  // "dmvt", "lipschitz", "s-procedure"
  std::string step;    // "1", "2", "observer", "controller"
  Verdict verdict = Verdict::NotRun;
  double margin = -1.0;  // proven relative margin (block <= -margin ||block||_F I); < 0: none
  double normK = -1.0;   // spectral norms; < 0: not part of this step
  double normL = -1.0;
  std::string status;    // the solver's status of the final attempt
  bool scaled = false;   // the final attempt used state and time scaling
  std::string reason;    // one line: why D / D?, or what the C rests on
};

}  // namespace obsctl::sweep
