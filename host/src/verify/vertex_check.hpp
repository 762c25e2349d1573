// The pieces every certificate is assembled from: a claim starts Proven, each exact sign
// check can only worsen it, and finishing with no vertex proves nothing. Shared by the
// continuous certificates (certificate.cpp) and the sampled-data one (host/src/sampled).
#pragma once

#include <string>

#include "verify/certificate.hpp"
#include "verify/exact.hpp"

namespace obsctl::verify {

Certificate startCertificate(std::string claim);

// Proves block < 0 with at least the required margin relative to ||block||_F; fills r's
// margins and result, records a failure line when it falls short, and appends r.
void judgeNegativeDefinite(VertexReport r, const RationalMatrix& block, double requiredRelativeMargin, Certificate& cert);

// m exactly symmetric and positive definite, or a failure named what.
void requirePositiveDefinite(const RationalMatrix& m, const std::string& what, Certificate& cert);

// certified, minMargin and minRelativeMargin from the vertices (none: not certified).
void finishCertificate(Certificate& cert);

}  // namespace obsctl::verify
