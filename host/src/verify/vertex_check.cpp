#include "verify/vertex_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace obsctl::verify {
namespace {

using Q = RationalMatrix;

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

double frobenius(const Q& s) {
  long double sum = 0.0L;
  for (int r = 0; r < s.rows(); ++r)
    for (int c = 0; c < s.cols(); ++c) {
      const long double v = s(r, c).get_d();
      sum += v * v;
    }
  return static_cast<double>(std::sqrt(sum));
}

void record(Certificate& cert, CheckResult result) { cert.worst = std::max(cert.worst, result); }

}  // namespace

// Proves block < 0 with a margin relative to the block's size, and records the outcome.
void judgeNegativeDefinite(VertexReport r, const Q& block, double required, Certificate& cert) {
  r.largestEigenvalue = static_cast<double>(largestEigenvalue(block));
  const double scale = std::max(frobenius(block), std::numeric_limits<double>::min());
  r.size = scale;
  r.margin = provenNegativeMargin(block, -r.largestEigenvalue);
  r.relativeMargin = r.margin >= 0.0 ? r.margin / scale : -1.0;
  r.result = r.margin < 0.0                   ? CheckResult::NotDefinite
             : r.relativeMargin >= required ? CheckResult::Proven
                                            : CheckResult::ThinMargin;
  record(cert, r.result);
  if (!r.ok())
    cert.failures.push_back("vertex " + r.label + ": largest eigenvalue " + number(r.largestEigenvalue) +
                            (r.margin >= 0.0 ? ", proven margin " + number(r.relativeMargin) + " (relative) below the required " + number(required)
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
