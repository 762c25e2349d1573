#include "relax/relaxed_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "relax/dyadic.hpp"
#include "relax/lft.hpp"
#include "relax/pd_proof.hpp"
#include "util/text.hpp"

namespace obsctl::relax {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using verify::CheckResult;

DyadicMatrix exact(const MatrixXd& m) { return DyadicMatrix::fromDouble(m); }

// One uncertain term He(u v^T) of the lemma: u a column of U, v a row of V (dyadic).
struct Term {
  DyadicMatrix u;  // N x 1
  DyadicMatrix v;  // 1 x N
};

// The relaxation's pieces: N (the centre block), the terms, D.
struct Relaxation {
  DyadicMatrix N;
  std::vector<Term> terms;
  VectorXd D;
};

void fail(verify::Certificate& cert, CheckResult r, const std::string& line) {
  cert.worst = std::max(cert.worst, r);
  cert.failures.push_back(line);
}

void requirePositive(const DyadicMatrix& m, const std::string& what, verify::Certificate& cert) {
  if (!m.isSymmetric()) return fail(cert, CheckResult::NotDefinite, what + " is not symmetric");
  if (!provePositiveDefinite(m)) fail(cert, CheckResult::NotDefinite, what + " is not positive definite (exact check)");
}

double frobenius(const MatrixXd& m) { return m.norm(); }

// The proof of R + m diag(I, 0) < 0 and the report: one "vertex" entry that stands for
// every vertex of the box.
void judge(const Relaxation& rel, double required, const std::string& label, verify::Certificate& cert) {
  const int N = rel.N.rows();
  const int nd = static_cast<int>(rel.terms.size());
  verify::VertexReport r;
  r.label = label;
  for (int k = 0; k < nd; ++k)
    if (!(rel.D(k) > 0.0) || !std::isfinite(rel.D(k))) {
      fail(cert, CheckResult::NotDefinite, "multiplier D(" + std::to_string(k + 1) + ") = " + shortNumber(rel.D(k)) + " is not positive");
      cert.vertices.push_back(r);
      return;
    }
  // R = [[N + V^T D V, U], [U^T, -D]], exact.
  DyadicMatrix R(N + nd, N + nd);
  DyadicMatrix top = rel.N;
  for (int k = 0; k < nd; ++k) {
    const DyadicMatrix dk = exact(MatrixXd::Constant(1, 1, rel.D(k)));
    top = top + rel.terms[static_cast<std::size_t>(k)].v.transpose() * dk * rel.terms[static_cast<std::size_t>(k)].v;
    R.setBlock(0, N + k, rel.terms[static_cast<std::size_t>(k)].u);
    R.setBlock(N + k, 0, rel.terms[static_cast<std::size_t>(k)].u.transpose());
    R.setBlock(N + k, N + k, (-1.0) * dk);
  }
  R.setBlock(0, 0, top);

  // Floating estimates: the block bound's largest eigenvalue and the size bound.
  const MatrixXd nd_ = rel.N.toDouble();
  MatrixXd bound = top.toDouble();
  double size = frobenius(nd_);
  for (int k = 0; k < nd; ++k) {
    const VectorXd u = rel.terms[static_cast<std::size_t>(k)].u.toDouble();
    const VectorXd v = rel.terms[static_cast<std::size_t>(k)].v.toDouble().transpose();
    bound += u * u.transpose() / rel.D(k);
    const MatrixXd uv = u * v.transpose();
    size += frobenius(uv + uv.transpose());
  }
  size *= 1.0 + 1e-12;  // the floating sum above, rounded up
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(0.5 * (bound + bound.transpose()), Eigen::EigenvaluesOnly);
  r.largestEigenvalue = eig.eigenvalues().maxCoeff();
  r.size = size;

  MatrixXd j = MatrixXd::Zero(N + nd, N + nd);
  j.topLeftCorner(N, N) = MatrixXd::Identity(N, N);
  const MarginProof proof = provePositiveMargin((-1.0) * R, exact(j), -r.largestEigenvalue, required * size);
  r.margin = proof.margin;
  r.relativeMargin = r.margin >= 0.0 ? r.margin / size : -1.0;
  r.result = r.margin < 0.0 ? CheckResult::NotDefinite : r.relativeMargin >= required ? CheckResult::Proven : CheckResult::ThinMargin;
  cert.worst = std::max(cert.worst, r.result);
  if (!r.ok())
    cert.failures.push_back(label + ": bound's largest eigenvalue " + shortNumber(r.largestEigenvalue) +
                            (r.margin >= 0.0 ? ", proven margin " + shortNumber(r.relativeMargin) + " (relative) below the required " + shortNumber(required)
                                             : ", relaxation block not proven negative definite"));
  cert.vertices.push_back(r);
}

verify::Certificate start(std::string claim) {
  verify::Certificate cert;
  cert.claim = std::move(claim);
  cert.worst = CheckResult::Proven;
  return cert;
}

void finish(verify::Certificate& cert) {
  if (cert.vertices.empty()) cert.worst = CheckResult::NotDefinite;
  cert.certified = cert.worst == CheckResult::Proven;
  cert.minMargin = cert.vertices.empty() ? -1.0 : cert.vertices.front().margin;
  cert.minRelativeMargin = cert.vertices.empty() ? -1.0 : cert.vertices.front().relativeMargin;
}

// e_i (size x 1) times a dyadic scalar column or row.
DyadicMatrix unitRow(int size, int at, const DyadicMatrix& value) {
  DyadicMatrix v(1, size);
  v.setBlock(0, at, value);
  return v;
}

std::string boxLabel(const Polytope& poly, bool augmented) {
  const std::size_t q = poly.fCoords.size(), rg = poly.gCoords.size();
  std::ostringstream s;
  s << "D-scaled relaxation: every ";
  if (augmented)
    s << "(a_c, a_o, b) in the box (" << std::ldexp(1.0, static_cast<int>(2 * q + rg)) << " vertices, multiplier of size " << 2 * q + rg << ")";
  else
    s << "a_c in the box (" << std::ldexp(1.0, static_cast<int>(q)) << " vertices, multiplier of size " << q << ")";
  return s.str();
}

bool sameSize(const VectorXd& D, std::size_t want, verify::Certificate& cert) {
  if (static_cast<std::size_t>(D.size()) == want) return true;
  fail(cert, CheckResult::NotDefinite, "multiplier has " + std::to_string(D.size()) + " entries, expected " + std::to_string(want));
  finish(cert);
  return false;
}

}  // namespace

verify::Certificate certifyControllerRelaxed(const Polytope& poly, const verify::CostTerms& cost, const MatrixXd& K,
                                             const MatrixXd& Pc, const VectorXd& D, double required) {
  verify::Certificate cert =
      start("He(Pc (A(a_c) - B K)) + [I; -K]^T M+ [I; -K] + 2 mu Pc < 0 for every a_c in the box (D-scaled relaxation)");
  if (!sameSize(D, poly.fCoords.size(), cert)) return cert;
  const int n = static_cast<int>(poly.A.rows());
  const DyadicMatrix pc = exact(Pc), k = exact(K), b = exact(poly.B);
  requirePositive(pc, "Pc", cert);
  DyadicMatrix ik(n + k.rows(), n);
  ik.setBlock(0, 0, DyadicMatrix::identity(n));
  ik.setBlock(n, 0, (-1.0) * k);
  const DyadicMatrix cross = ik.transpose() * exact(cost.Mplus) * ik;
  Relaxation rel;
  rel.N = hermitianPart(pc * (exactCentre(poly.A, poly.fCoords) - b * k)) + (2.0 * cost.mu) * pc + cross;
  const std::vector<DyadicMatrix> radius = exactRadii(poly.fCoords);
  for (std::size_t i = 0; i < poly.fCoords.size(); ++i)
    rel.terms.push_back({pc.block(0, poly.fCoords[i].row, n, 1), unitRow(n, poly.fCoords[i].col, radius[i])});
  rel.D = D;
  judge(rel, required, boxLabel(poly, false), cert);
  finish(cert);
  return cert;
}

verify::Certificate certifyAugmentedRelaxed(const Polytope& poly, const verify::CostTerms& cost, const MatrixXd& K,
                                            const MatrixXd& L, const MatrixXd& Pc, const MatrixXd& P0, const VectorXd& D,
                                            double required) {
  verify::Certificate cert = start(
      "dV/dt + [x;u]^T M+ [x;u] + 2 mu V < 0 for every (a_c, a_o, b) in the box of the augmented system (D-scaled relaxation)");
  const std::size_t q = poly.fCoords.size(), rg = poly.gCoords.size();
  if (!sameSize(D, 2 * q + rg, cert)) return cert;
  const int n = static_cast<int>(poly.A.rows());
  const int m = static_cast<int>(poly.B.cols());
  const DyadicMatrix pc = exact(Pc), p0 = exact(P0), k = exact(K), l = exact(L), b = exact(poly.B);
  requirePositive(pc, "Pc", cert);
  requirePositive(p0, "P0", cert);
  if (!(cost.M.array() == cost.Mplus.array()).all()) requirePositive(exact(cost.Mplus) - exact(cost.M), "M+ - M", cert);

  DyadicMatrix t(n + m, 2 * n);  // [x; u] = T [x; e]
  t.setBlock(0, 0, DyadicMatrix::identity(n));
  t.setBlock(n, 0, (-1.0) * k);
  t.setBlock(n, n, k);
  const DyadicMatrix qt = t.transpose() * exact(cost.Mplus) * t;
  const DyadicMatrix bk = b * k;
  const DyadicMatrix pcbk = pc * bk;
  const DyadicMatrix z = p0 * l;
  const DyadicMatrix am = exactCentre(poly.A, poly.fCoords);
  const DyadicMatrix cm = exactCentre(poly.C, poly.gCoords);
  DyadicMatrix centre(2 * n, 2 * n);
  centre.setBlock(0, 0, hermitianPart(pc * (am - bk)) + (2.0 * cost.mu) * pc);
  centre.setBlock(0, n, pcbk);
  centre.setBlock(n, 0, pcbk.transpose());
  centre.setBlock(n, n, hermitianPart(p0 * am - z * cm) + (2.0 * cost.mu) * p0);
  Relaxation rel;
  rel.N = centre + qt;
  const std::vector<DyadicMatrix> fr = exactRadii(poly.fCoords), gr = exactRadii(poly.gCoords);
  const auto lower = [&](const DyadicMatrix& col) {  // [0; col]
    DyadicMatrix u(2 * n, 1);
    u.setBlock(n, 0, col);
    return u;
  };
  for (std::size_t i = 0; i < q; ++i) {  // a_c
    DyadicMatrix u(2 * n, 1);
    u.setBlock(0, 0, pc.block(0, poly.fCoords[i].row, n, 1));
    rel.terms.push_back({u, unitRow(2 * n, poly.fCoords[i].col, fr[i])});
  }
  for (std::size_t i = 0; i < q; ++i)  // a_o
    rel.terms.push_back({lower(p0.block(0, poly.fCoords[i].row, n, 1)), unitRow(2 * n, n + poly.fCoords[i].col, fr[i])});
  for (std::size_t i = 0; i < rg; ++i)  // b: -Z G(b) = -Z Cm - sum_k delta_k r_k (Z e_row) e_col^T
    rel.terms.push_back({lower((-1.0) * z.block(0, poly.gCoords[i].row, n, 1)), unitRow(2 * n, n + poly.gCoords[i].col, gr[i])});
  rel.D = D;
  judge(rel, required, boxLabel(poly, true), cert);
  finish(cert);
  return cert;
}

}  // namespace obsctl::relax
