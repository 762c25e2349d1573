#include "sweep/outcome.hpp"

namespace obsctl::sweep {

std::string verdictLetter(Verdict v) {
  switch (v) {
    case Verdict::Certified: return "C";
    case Verdict::CertifiedThin: return "C*";
    case Verdict::Infeasible:
    case Verdict::BeyondLimit: return "D";
    case Verdict::NumericalFailure:
    case Verdict::NotProven: return "D?";
    case Verdict::NotRun: return "-";
    case Verdict::NotApplicable: return "n/a";
  }
  return "?";
}

bool isFeasible(Verdict v) { return v == Verdict::Certified || v == Verdict::CertifiedThin; }

bool isGenuine(Verdict v) { return v == Verdict::Infeasible || v == Verdict::BeyondLimit; }

}  // namespace obsctl::sweep
