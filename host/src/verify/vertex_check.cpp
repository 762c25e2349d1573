#include "verify/vertex_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace obsctl::verify {
namespace {

using Q = RationalMatrix;

void record(Certificate& cert, CheckResult result) { cert.worst = std::max(cert.worst, result); }

}  // namespace

double frobeniusNorm(const Q& s) {
  long double sum = 0.0L;
  for (int r = 0; r < s.rows(); ++r)
    for (int c = 0; c < s.cols(); ++c) {
      const long double v = s(r, c).get_d();
      sum += v * v;
    }
  return static_cast<double>(std::sqrt(sum));
}


NegativeDefiniteProof proveNegativeDefinite(const Q& block) {
  NegativeDefiniteProof p;
  for (int i = 0; i < block.rows(); ++i)
    for (int j = 0; j < i; ++j)
      if (block(i, j) != block(j, i)) {
        p.symmetric = false;
        return p;
      }
  p.largestEigenvalue = static_cast<double>(largestEigenvalue(block));
  p.scale = std::max(frobeniusNorm(block), std::numeric_limits<double>::min());
  p.margin = provenNegativeMargin(block, std::isfinite(p.largestEigenvalue) ? -p.largestEigenvalue : 0.0);
  p.relativeMargin = p.margin >= 0.0 ? p.margin / p.scale : -1.0;
  return p;
}

// Proves block < 0 with a margin relative to the block's size, and records the outcome.
void judgeNegativeDefinite(VertexReport r, const Q& block, double required, Certificate& cert) {
  const NegativeDefiniteProof p = proveNegativeDefinite(block);
  // A block built from a Pc or P0 that is not exactly symmetric (requirePositiveDefinite has
  // said so) has no sign to prove: the vertex fails instead of the check stopping.
  if (!p.symmetric) {
    r.result = CheckResult::NotDefinite;
    record(cert, r.result);
    cert.failures.push_back("vertex " + r.label + ": the block is not symmetric");
    cert.vertices.push_back(r);
    return;
  }
  r.largestEigenvalue = p.largestEigenvalue;
  r.size = p.scale;
  r.margin = p.margin;
  r.relativeMargin = p.relativeMargin;
  r.result = r.margin < 0.0                   ? CheckResult::NotDefinite
             : r.relativeMargin >= required ? CheckResult::Proven
                                            : CheckResult::ThinMargin;
  record(cert, r.result);
  if (!r.ok())
    cert.failures.push_back("vertex " + r.label + ": largest eigenvalue " + shortNumber(r.largestEigenvalue) +
                            (r.margin >= 0.0 ? ", proven margin " + shortNumber(r.relativeMargin) + " (relative) below the required " + shortNumber(required)
                                             : ", not proven negative definite"));
  cert.vertices.push_back(r);
}

void requirePositiveDefinite(const Q& m, const std::string& what, Certificate& cert) {
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < r; ++c)
      if (m(r, c) != m(c, r)) {
        cert.failures.push_back(what + " is not symmetric");
        record(cert, CheckResult::NotDefinite);
        return;
      }
  if (!isPositiveDefinite(m)) {
    cert.failures.push_back(what + " is not positive definite (exact check)");
    record(cert, CheckResult::NotDefinite);
  }
}

Certificate startCertificate(std::string claim) {
  Certificate cert;
  cert.claim = std::move(claim);
  cert.worst = CheckResult::Proven;
  return cert;
}

void finishCertificate(Certificate& cert) {
  if (cert.vertices.empty()) record(cert, CheckResult::NotDefinite);
  cert.certified = cert.worst == CheckResult::Proven;
  cert.minMargin = std::numeric_limits<double>::infinity();
  cert.minRelativeMargin = std::numeric_limits<double>::infinity();
  for (const auto& v : cert.vertices) {
    cert.minMargin = std::min(cert.minMargin, v.margin);
    cert.minRelativeMargin = std::min(cert.minRelativeMargin, v.relativeMargin);
  }
  if (cert.vertices.empty()) cert.minMargin = cert.minRelativeMargin = -1.0;
}

}  // namespace obsctl::verify
