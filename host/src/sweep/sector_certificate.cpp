#include "sweep/sector_certificate.hpp"

#include <sstream>

#include "verify/exact.hpp"
#include "verify/vertex_check.hpp"

namespace obsctl::sweep {
namespace {

using Q = verify::RationalMatrix;

Q exact(const Eigen::MatrixXd& m) { return Q::fromDouble(m); }

// The solver's symmetric variables are symmetric by construction; averaging only guards
// against a mapping back that is not (and is exact for one that is).
Eigen::MatrixXd symmetric(const Eigen::MatrixXd& m) { return 0.5 * (m + m.transpose()); }

Q assemble(const Q& topLeft, const Q& topRight, const Q& bottomRight) {
  const int n = topLeft.rows();
  const int k = bottomRight.rows();
  Q out(n + k, n + k);
  out.setBlock(0, 0, topLeft);
  out.setBlock(0, n, topRight);
  out.setBlock(n, 0, topRight.transpose());
  out.setBlock(n, n, bottomRight);
  return out;
}

SectorProof judge(const Q& block, const Q& lyapunov, const std::string& lyapunovName, double required) {
  SectorProof p;
  if (!verify::isPositiveDefinite(lyapunov)) {
    p.failure = lyapunovName + " is not positive definite (exact check)";
    return p;
  }
  const verify::NegativeDefiniteProof proof = verify::proveNegativeDefinite(block);
  p.margin = proof.margin;
  p.relativeMargin = proof.relativeMargin;
  p.proven = proof.meets(required);
  if (!p.proven) {
    std::ostringstream s;
    if (!proof.symmetric)
      s << "the LMI block is not symmetric";
    else if (p.margin < 0.0)
      s << "the LMI block is not proven negative definite (largest eigenvalue about " << proof.largestEigenvalue << ")";
    else
      s << "proven relative margin " << p.relativeMargin << " below the required " << required;
    p.failure = s.str();
  }
  return p;
}

}  // namespace

SectorProof proveObserver(const SectorModel& m, const Eigen::MatrixXd& P, const Eigen::MatrixXd& L,
                          const Eigen::MatrixXd& T, double required) {
  const Q p = exact(symmetric(P));
  const Q t = exact(T);
  const Q g = exact(m.G);
  const Q closed = exact(m.A) - exact(L) * exact(m.C);
  const Q block = assemble(verify::hermitianPart(p * closed) + g.transpose() * t * g, p * exact(m.E),
                           mpq_class(-1) * t);
  return judge(block, p, "P", required);
}

SectorProof proveController(const SectorModel& m, const Eigen::MatrixXd& W, const Eigen::MatrixXd& K,
                            const Eigen::MatrixXd& M, double required) {
  const Q w = exact(symmetric(W));
  const Q mu = exact(M);
  const Q e = exact(m.E);
  const Q closed = exact(m.A) - exact(m.B) * exact(K);
  const Q block = assemble(verify::hermitianPart(closed * w) + e * mu * e.transpose(), w * exact(m.G).transpose(),
                           mpq_class(-1) * mu);
  return judge(block, w, "W", required);
}

}  // namespace obsctl::sweep
