#include "sweep/sector_lmis.hpp"

#include <vector>

#include "lmi/lmi_builder.hpp"

namespace obsctl::sweep {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

MatrixXd he(const MatrixXd& x) { return x + x.transpose(); }

constexpr double kNormalisedMargin = 1.0;

bool solved(const solver::SdpResult& r) {
  return r.status == solver::SdpStatus::Optimal || r.status == solver::SdpStatus::NearOptimal;
}

std::vector<lmi::ScalarVar> multiplierVars(Variables& v, const SectorModel& m) {
  std::vector<lmi::ScalarVar> out;
  for (int k = 0; k < m.multipliers(); ++k) out.push_back(v.scalar());
  return out;
}

VectorXd values(const VectorXd& y, const std::vector<lmi::ScalarVar>& vars) {
  VectorXd out(static_cast<Eigen::Index>(vars.size()));
  for (std::size_t k = 0; k < vars.size(); ++k) out(static_cast<Eigen::Index>(k)) = Variables::value(y, vars[k]);
  return out;
}

// [[b I, X^T], [X, b I]] >= 0  <=>  ||X||_2 <= b: charging b in the objective keeps the
// gain variable from growing without need (a homogeneous LMI alone does not bound it).
void requireNormAtMost(lmi::LmiBuilder& lmi, const lmi::MatrixVar& x, const lmi::ScalarVar& b) {
  lmi.requirePositiveDefinite(
      [x, b](const VectorXd& y) {
        const MatrixXd xv = Variables::value(y, x);
        const double bv = Variables::value(y, b);
        MatrixXd out(xv.rows() + xv.cols(), xv.rows() + xv.cols());
        out << bv * MatrixXd::Identity(xv.cols(), xv.cols()), xv.transpose(), xv, bv * MatrixXd::Identity(xv.rows(), xv.rows());
        return out;
      },
      0.0);
}

void requireMultipliersPositive(lmi::LmiBuilder& lmi, const std::vector<lmi::ScalarVar>& vars, double eps) {
  for (const auto& t : vars)
    lmi.requirePositiveDefinite([t](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, t)); }, eps);
}

}  // namespace

MatrixXd multiplierMatrix(const SectorModel& m, const VectorXd& v) {
  if (m.sharedMultiplier) return v(0) * MatrixXd::Identity(m.channels(), m.channels());
  return v.asDiagonal();
}

SectorObserver solveSectorObserver(const SectorModel& m, double eps, const solver::SdpSolver& solver,
                                   const solver::SdpOptions& options) {
  const auto n = static_cast<int>(m.A.rows());
  const auto p = static_cast<int>(m.C.rows());
  const int k = m.channels();
  Variables v;
  const auto P = v.symmetric(n);
  const auto Z = v.matrix(n, p);
  const auto taus = multiplierVars(v, m);
  const auto zNorm = v.scalar();
  lmi::LmiBuilder lmi(v);
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        const MatrixXd pv = Variables::value(y, P);
        const MatrixXd t = multiplierMatrix(m, values(y, taus));
        const MatrixXd pe = pv * m.E;
        MatrixXd blk(n + k, n + k);
        blk << he(pv * m.A - Variables::value(y, Z) * m.C) + m.G.transpose() * t * m.G, pe, pe.transpose(), -t;
        return blk;
      },
      kNormalisedMargin);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, P); }, eps);
  requireMultipliersPositive(lmi, taus, eps);
  requireNormAtMost(lmi, Z, zNorm);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, P).trace() + Variables::value(y, zNorm); });

  SectorObserver out;
  out.solve = solver.solve(lmi.problem(), options);
  if (solved(out.solve)) {
    out.P = Variables::value(out.solve.y, P);
    out.L = out.P.inverse() * Variables::value(out.solve.y, Z);
    out.T = multiplierMatrix(m, values(out.solve.y, taus));
  }
  return out;
}

SectorController solveSectorController(const SectorModel& m, double eps, const solver::SdpSolver& solver,
                                       const solver::SdpOptions& options) {
  const auto n = static_cast<int>(m.A.rows());
  const auto inputs = static_cast<int>(m.B.cols());
  const int k = m.channels();
  Variables v;
  const auto W = v.symmetric(n);
  const auto Y = v.matrix(inputs, n);
  const auto mus = multiplierVars(v, m);
  const auto yNorm = v.scalar();
  lmi::LmiBuilder lmi(v);
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        const MatrixXd w = Variables::value(y, W);
        const MatrixXd mu = multiplierMatrix(m, values(y, mus));
        const MatrixXd gw = m.G * w;
        MatrixXd blk(n + k, n + k);
        blk << he(m.A * w - m.B * Variables::value(y, Y)) + m.E * mu * m.E.transpose(), gw.transpose(), gw, -mu;
        return blk;
      },
      kNormalisedMargin);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, W); }, eps);
  requireMultipliersPositive(lmi, mus, eps);
  requireNormAtMost(lmi, Y, yNorm);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, W).trace() + Variables::value(y, yNorm); });

  SectorController out;
  out.solve = solver.solve(lmi.problem(), options);
  if (solved(out.solve)) {
    out.W = Variables::value(out.solve.y, W);
    out.K = Variables::value(out.solve.y, Y) * out.W.inverse();
    out.M = multiplierMatrix(m, values(out.solve.y, mus));
  }
  return out;
}

}  // namespace obsctl::sweep
