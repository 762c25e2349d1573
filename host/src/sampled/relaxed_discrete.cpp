#include "sampled/relaxed_discrete.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "relax/pd_proof.hpp"
#include "verify/vertex_check.hpp"

namespace obsctl::sampled {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using relax::DyadicMatrix;
using Q = RationalMatrix;

DyadicMatrix dyadic(const Q& m) { return DyadicMatrix::fromRational(m); }
DyadicMatrix exact(const MatrixXd& m) { return DyadicMatrix::fromDouble(m); }

Q scalar(const mpq_class& v) {
  Q s(1, 1);
  s(0, 0) = v;
  return s;
}

// base + the mid value of every coordinate.
Q atCentre(Q base, const std::vector<StepCoordinate>& coords) {
  for (const StepCoordinate& c : coords) base(c.row, c.col) += (c.lo + c.hi) / 2;
  return base;
}

MatrixXd he(const MatrixXd& x) { return x + x.transpose(); }

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// -T(0) with the multiplier's V^T D V, the U columns and -D: R in the exact (1 / h) form.
DyadicMatrix exactRelaxation(const DiscreteLft& loop, const DyadicMatrix& p, const VectorXd& D) {
  const int n2 = 2 * loop.n;
  const int nd = static_cast<int>(loop.terms());
  const DyadicMatrix pphi = p * loop.phi0;
  DyadicMatrix top = relax::hermitianPart(pphi) + loop.qt;
  DyadicMatrix R(2 * n2 + nd, 2 * n2 + nd);
  for (int k = 0; k < nd; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    const DyadicMatrix dk = exact(MatrixXd::Constant(1, 1, D(k)));
    top = top + loop.v[kk].transpose() * dk * loop.v[kk];
    const DyadicMatrix pu = p * loop.u[kk];
    DyadicMatrix col(2 * n2, 1);
    col.setBlock(0, 0, pu);
    col.setBlock(n2, 0, (-1.0) * pu);
    R.setBlock(0, 2 * n2 + k, col);
    R.setBlock(2 * n2 + k, 0, col.transpose());
    R.setBlock(2 * n2 + k, 2 * n2 + k, (-1.0) * dk);
  }
  R.setBlock(0, 0, top);
  R.setBlock(0, n2, (-1.0) * pphi.transpose());
  R.setBlock(n2, 0, (-1.0) * pphi);
  // rate * P, column by column (the rate is a 1 x 1 matrix).
  DyadicMatrix scaledP(p.rows(), p.cols());
  for (int c = 0; c < p.cols(); ++c) scaledP.setBlock(0, c, p.block(0, c, p.rows(), 1) * loop.rate);
  R.setBlock(n2, n2, (-1.0) * scaledP);
  return R;
}

DyadicMatrix marginShift(int n2, int nd) {
  MatrixXd j = MatrixXd::Zero(2 * n2 + nd, 2 * n2 + nd);
  j.topLeftCorner(n2, n2).setIdentity();
  return exact(j);
}

struct Judged {
  verify::VertexReport report;
  bool positive = false;  // P > 0 proven
  bool multiplierOk = false;
};

Judged judge(const DiscreteLft& loop, const MatrixXd& P, const VectorXd& D, double required, verify::Certificate& cert) {
  Judged out;
  verify::VertexReport& r = out.report;
  const std::size_t q = loop.fCount, rg = loop.gCount;
  std::ostringstream label;
  label << "D-scaled relaxation: every (a_c, a_o, b) in the box (" << std::ldexp(1.0, static_cast<int>(2 * q + rg))
        << " vertices, multiplier of size " << 2 * q + rg << ")";
  r.label = label.str();
  const int n2 = 2 * loop.n;
  const auto fail = [&](const std::string& line) {
    cert.worst = verify::CheckResult::NotDefinite;
    cert.failures.push_back(line);
  };
  if (P.rows() != n2 || P.cols() != n2) {
    fail("P is not " + std::to_string(n2) + " square");
    return out;
  }
  if (static_cast<std::size_t>(D.size()) != loop.terms()) {
    fail("multiplier has " + std::to_string(D.size()) + " entries, expected " + std::to_string(loop.terms()));
    return out;
  }
  if (!(P.array() == P.transpose().array()).all() || !P.allFinite()) {
    fail("P is not exactly symmetric");
    return out;
  }
  for (Eigen::Index k = 0; k < D.size(); ++k)
    if (!(D(k) > 0.0) || !std::isfinite(D(k))) {
      fail("multiplier D(" + std::to_string(k + 1) + ") = " + number(D(k)) + " is not positive");
      return out;
    }
  out.multiplierOk = true;
  const DyadicMatrix p = exact(P);
  out.positive = relax::provePositiveDefinite(p);
  if (!out.positive) fail("P is not positive definite (exact check)");

  const DiscreteLftDouble dbl = toDouble(loop);
  const double h = loop.h.get_d();
  const MatrixXd Rh = relaxationBlock(dbl, P, D, h);
  r.size = decreaseSizeBound(dbl, P, h);
  const double estimate = marginEstimate(Rh, n2);
  r.largestEigenvalue = -estimate;
  const relax::MarginProof proof =
      relax::provePositiveMargin((-1.0) * exactRelaxation(loop, p, D), marginShift(n2, static_cast<int>(loop.terms())), estimate,
                                 required * r.size);
  r.margin = proof.margin;
  r.relativeMargin = r.margin >= 0.0 ? r.margin / r.size : -1.0;
  r.result = r.margin < 0.0 ? verify::CheckResult::NotDefinite
                            : r.relativeMargin >= required ? verify::CheckResult::Proven : verify::CheckResult::ThinMargin;
  cert.worst = std::max(cert.worst, r.result);
  if (!r.ok())
    cert.failures.push_back(r.label + ": " +
                            (r.margin >= 0.0 ? "proven margin " + number(r.relativeMargin) + " (relative) below the required " + number(required)
                                             : "relaxation block not proven negative definite (largest decrease eigenvalue bound " +
                                                   number(-estimate) + ")"));
  return out;
}

}  // namespace

DiscreteLft discreteLft(const DiscreteModel& model, const MatrixXd& Mplus, const VectorXd& z0) {
  DiscreteLft out;
  const int n = model.n();
  out.n = n;
  out.h = model.h;
  const mpq_class rate = 1 / model.h;
  out.rate = dyadic(scalar(rate));
  out.z0 = z0;
  out.fCount = model.f.size();
  out.gCount = model.g.size();
  const Q bk = model.hB * model.K;
  Q ad(2 * n, 2 * n);
  ad.setBlock(0, 0, atCentre(model.Ax, model.f) - bk);
  ad.setBlock(0, n, bk);
  ad.setBlock(n, n, atCentre(model.Ax, model.f) - model.hL * atCentre(model.C, model.g));
  out.phi0 = dyadic(rate * (ad - Q::identity(2 * n)));
  out.qt = dyadic(rate * stepCostWeight(model, Mplus));
  const auto unit = [&](int at, const mpq_class& value, bool row) {
    Q m = row ? Q(1, 2 * n) : Q(2 * n, 1);
    if (row)
      m(0, at) = value;
    else
      m(at, 0) = value;
    return dyadic(m);
  };
  for (int part = 0; part < 2; ++part)  // a_c (x part), then a_o (e part)
    for (const StepCoordinate& c : model.f) {
      out.u.push_back(unit(part * n + c.row, 1, false));
      out.v.push_back(unit(part * n + c.col, rate * (c.hi - c.lo) / 2, true));
    }
  const Q rateL = rate * model.hL;
  for (const StepCoordinate& c : model.g) {
    Q col(2 * n, 1);
    for (int i = 0; i < n; ++i) col(n + i, 0) = -rateL(i, c.row);
    out.u.push_back(dyadic(col));
    out.v.push_back(unit(n + c.col, (c.hi - c.lo) / 2, true));
  }
  return out;
}

DiscreteLftDouble toDouble(const DiscreteLft& loop) {
  DiscreteLftDouble d;
  d.phi0 = loop.phi0.toDouble();
  d.qt = loop.qt.toDouble();
  const int n2 = 2 * loop.n;
  const Eigen::Index nd = static_cast<Eigen::Index>(loop.terms());
  d.U = MatrixXd::Zero(n2, nd);
  d.V = MatrixXd::Zero(nd, n2);
  for (Eigen::Index k = 0; k < nd; ++k) {
    d.U.col(k) = loop.u[static_cast<std::size_t>(k)].toDouble();
    d.V.row(k) = loop.v[static_cast<std::size_t>(k)].toDouble();
  }
  d.h = loop.h.get_d();
  return d;
}

MatrixXd relaxationBlock(const DiscreteLftDouble& loop, const MatrixXd& P, const VectorXd& D, double h) {
  const Eigen::Index n2 = P.rows(), nd = loop.U.cols();
  const double sh = std::sqrt(h);
  const MatrixXd pphi = P * loop.phi0;
  const MatrixXd pu = P * loop.U;
  MatrixXd R = MatrixXd::Zero(2 * n2 + nd, 2 * n2 + nd);
  R.topLeftCorner(n2, n2) = he(pphi) + loop.qt + loop.V.transpose() * D.asDiagonal() * loop.V;
  R.block(0, n2, n2, n2) = -sh * pphi.transpose();
  R.block(n2, 0, n2, n2) = -sh * pphi;
  R.block(n2, n2, n2, n2) = -P;
  R.block(0, 2 * n2, n2, nd) = pu;
  R.block(n2, 2 * n2, n2, nd) = -sh * pu;
  R.block(2 * n2, 0, nd, n2) = pu.transpose();
  R.block(2 * n2, n2, nd, n2) = -sh * pu.transpose();
  R.bottomRightCorner(nd, nd) = -MatrixXd(D.asDiagonal());
  return R;
}

double decreaseSizeBound(const DiscreteLftDouble& loop, const MatrixXd& P, double h) {
  // D(delta) = D0 + sum_k delta_k He((P + h Phi0^T P) u_k v_k^T) + h sum_kl delta_k delta_l v_k^T (u_k^T P u_l) v_l,
  // D0 = He(P Phi0) + Qt + h Phi0^T P Phi0; each piece bounded on its own, the h parts apart
  // so that the bound grows with h.
  const MatrixXd pphi = P * loop.phi0;
  double size = (he(pphi) + loop.qt).norm() + h * (loop.phi0.transpose() * pphi).norm();
  const MatrixXd pu = P * loop.U;
  const MatrixXd phiPu = loop.phi0.transpose() * pu;
  for (Eigen::Index k = 0; k < loop.U.cols(); ++k) {
    const MatrixXd a = pu.col(k) * loop.V.row(k), b = phiPu.col(k) * loop.V.row(k);
    size += he(a).norm() + h * he(b).norm();
  }
  const MatrixXd gram = (loop.U.transpose() * pu).cwiseAbs();
  const VectorXd vn = loop.V.rowwise().norm();
  size += h * vn.dot(gram * vn);
  return size * (1.0 + 1e-12);
}

MatrixXd reducedBlock(const MatrixXd& R, int n2) {
  const Eigen::Index rest = R.rows() - n2;
  const MatrixXd r22 = R.bottomRightCorner(rest, rest);
  const Eigen::LDLT<MatrixXd> ldlt(-r22);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all()) return {};
  const MatrixXd r12 = R.topRightCorner(n2, rest);
  const MatrixXd schur = R.topLeftCorner(n2, n2) + r12 * ldlt.solve(MatrixXd(r12.transpose()));
  return 0.5 * (schur + schur.transpose());
}

double marginEstimate(const MatrixXd& R, int n2) {
  const MatrixXd schur = reducedBlock(R, n2);
  if (schur.size() == 0) return -1.0;
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(schur, Eigen::EigenvaluesOnly);
  return eig.info() == Eigen::Success ? -eig.eigenvalues().maxCoeff() : -1.0;
}

DiscreteCertificate certifyDiscreteRelaxed(const DiscreteLft& loop, const MatrixXd& P, const VectorXd& D, double required) {
  DiscreteCertificate out;
  out.P = P;
  out.check = verify::startCertificate(
      "[[P - W, Ad^T P], [P Ad, P]] > 0 at every point of the sampled loop's box (D-scaled relaxation): V(z+) - V(z) <= -z^T W z");
  const Judged j = judge(loop, P, D, required, out.check);
  if (j.multiplierOk) out.check.vertices.push_back(j.report);
  if (j.positive && j.report.margin >= 0.0) {
    // Two proven decrease rates, the better kept. From the margin: with lambda I - P > 0
    // proven, Ad^T P Ad <= P - W - h m I <= (1 - h m / lambda) P. From the relaxation itself:
    // R + l diag(P, 0) < 0 gives Ad^T P Ad <= (1 - h l) P - W, l from the generalized
    // eigenvalue of the reduced block against P.
    const MatrixXd sym = 0.5 * (P + P.transpose());
    double lambda = Eigen::SelfAdjointEigenSolver<MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff() * (1.0 + 1e-9);
    for (int tries = 0; tries < 4 && !relax::provePositiveDefinite(exact(lambda * MatrixXd::Identity(P.rows(), P.cols())) - exact(P)); ++tries)
      lambda *= 2.0;
    mpq_class rho = 1 - loop.h * mpq_class(j.report.margin) / mpq_class(lambda);
    const int n2 = 2 * loop.n;
    const MatrixXd reduced = reducedBlock(relaxationBlock(toDouble(loop), P, D, loop.h.get_d()), n2);
    if (reduced.size() > 0) {
      const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> gen(-reduced, sym, Eigen::EigenvaluesOnly);
      const double estimate = gen.info() == Eigen::Success ? gen.eigenvalues().minCoeff() : 0.0;
      if (estimate > 0.0) {
        const DyadicMatrix p = exact(P);
        DyadicMatrix shift(2 * n2 + static_cast<int>(loop.terms()), 2 * n2 + static_cast<int>(loop.terms()));
        shift.setBlock(0, 0, p);
        const relax::MarginProof decay = relax::provePositiveMargin((-1.0) * exactRelaxation(loop, p, D), shift, estimate, 0.0);
        if (decay.margin > 0.0) rho = std::min(rho, mpq_class(1 - loop.h * mpq_class(decay.margin)));
      }
    }
    double up = rho.get_d();
    while (mpq_class(up) < rho) up = std::nextafter(up, 2.0);
    out.rho.push_back(up);
    out.rhoMax = up;
  }
  verify::finishCertificate(out.check);
  out.costBound = loop.z0.size() == P.rows() ? loop.z0.dot(P * loop.z0) : 0.0;
  return out;
}

bool provenDiscreteRelaxed(const DiscreteLft& loop, const MatrixXd& P, const VectorXd& D, double required) {
  verify::Certificate cert = verify::startCertificate("");
  const Judged j = judge(loop, P, D, required, cert);
  return j.positive && j.report.ok() && cert.worst == verify::CheckResult::Proven;
}

}  // namespace obsctl::sampled
