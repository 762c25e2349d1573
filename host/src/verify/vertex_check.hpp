// The pieces every certificate is assembled from: a claim starts Proven, each exact sign
// check can only worsen it, and finishing with no vertex proves nothing. Shared by the
// continuous certificates (certificate.cpp) and the sampled-data one (host/src/sampled).
#pragma once

#include <string>

#include "verify/certificate.hpp"
#include "verify/exact.hpp"
#include "util/text.hpp"

namespace obsctl::verify {

// The Frobenius norm of an exact matrix, in long double: the scale of a relative margin.
double frobeniusNorm(const RationalMatrix& m);

// The one sign proof every LMI block goes through: block < 0, proven exactly with a margin
// (provenNegativeMargin, started from the largest eigenvalue's estimate), and that margin
// relative to ||block||_F. A block that is not exactly symmetric has no sign: symmetric
// false and nothing else computed.
struct NegativeDefiniteProof {
  bool symmetric = true;
  double largestEigenvalue = 0.0;  // estimate, for messages
  double scale = 0.0;              // ||block||_F (at least the smallest double)
  double margin = -1.0;            // proven; < 0: not proven negative definite
  double relativeMargin = -1.0;    // margin / scale; -1 when not proven
  bool meets(double requiredRelativeMargin) const { return symmetric && margin >= 0.0 && relativeMargin >= requiredRelativeMargin; }
};
NegativeDefiniteProof proveNegativeDefinite(const RationalMatrix& block);

Certificate startCertificate(std::string claim);

// Proves block < 0 with at least the required margin relative to ||block||_F; fills r's
// margins and result, records a failure line when it falls short, and appends r.
void judgeNegativeDefinite(VertexReport r, const RationalMatrix& block, double requiredRelativeMargin, Certificate& cert);

// m exactly symmetric and positive definite, or a failure named what.
void requirePositiveDefinite(const RationalMatrix& m, const std::string& what, Certificate& cert);

// certified, minMargin and minRelativeMargin from the vertices (none: not certified).
void finishCertificate(Certificate& cert);

}  // namespace obsctl::verify
