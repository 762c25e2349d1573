#include "sweep/sector_lmis.hpp"

#include <vector>

#include "lmi/lmi_builder.hpp"

namespace obsctl::sweep {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

MatrixXd he(const MatrixXd& x) { return x + x.transpose(); }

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

// P >= sigma I and [[b sigma I, X^T], [X, b sigma I]] >= 0 give ||P^-1 X|| (or ||X P^-1||) <= b:
// the gain bound of the DMVT steps (docs/method.md, Bounded objectives), in the solver's coordinates.
// Without a bound the margin objective is degenerate: the gain grows without bound along
// its optimal face. (Stating it in the original coordinates, Po >= sigma I with Po = D^-1 Ps D^-1,
// is far more conservative: ||Z|| <= b sigma then bounds ||L|| by b times the condition
// number of Po, and CSDP declared both baselines infeasible from gamma = 33300 on.)
void requireGainAtMost(lmi::LmiBuilder& lmi, const lmi::SymmetricVar& lyapunov, const lmi::MatrixVar& x,
                       const lmi::ScalarVar& sigma, double bound, double eps) {
  lmi.requirePositiveDefinite(
      [lyapunov, sigma](const VectorXd& y) {
        const MatrixXd p = Variables::value(y, lyapunov);
        return MatrixXd(p - Variables::value(y, sigma) * MatrixXd::Identity(p.rows(), p.cols()));
      },
      0.0);
  lmi.requirePositiveDefinite(
      [x, sigma, bound](const VectorXd& y) {
        const MatrixXd xv = Variables::value(y, x);
        const double b = bound * Variables::value(y, sigma);
        MatrixXd out(xv.rows() + xv.cols(), xv.rows() + xv.cols());
        out << b * MatrixXd::Identity(xv.cols(), xv.cols()), xv.transpose(), xv, b * MatrixXd::Identity(xv.rows(), xv.rows());
        return out;
      },
      0.0);
  lmi.requirePositiveDefinite([sigma](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, sigma)); },
                              eps);
}

void requireMultipliersPositive(lmi::LmiBuilder& lmi, const std::vector<lmi::ScalarVar>& vars, double eps) {
  for (const auto& t : vars)
    lmi.requirePositiveDefinite([t](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, t)); }, eps);
}

// -s Mt <= block <= -Mt.
void requireBetween(lmi::LmiBuilder& lmi, const lmi::AffineMatrix& block, const VectorXd& metric,
                    const lmi::ScalarVar& s) {
  const MatrixXd mt = metric.asDiagonal();
  lmi.requireNegativeDefinite([block, mt](const VectorXd& y) { return MatrixXd(block(y) + mt); }, 0.0);
  lmi.requirePositiveDefinite(
      [block, mt, s](const VectorXd& y) { return MatrixXd(block(y) + Variables::value(y, s) * mt); }, 0.0);
}

}  // namespace

MatrixXd multiplierMatrix(const SectorModel& m, const VectorXd& v) {
  if (m.sharedMultiplier) return v(0) * MatrixXd::Identity(m.channels(), m.channels());
  return v.asDiagonal();
}

SectorObserver solveSectorObserver(const SectorModel& m, const VectorXd& metric, double maxGain, double eps,
                                   const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const auto n = static_cast<int>(m.A.rows());
  const auto p = static_cast<int>(m.C.rows());
  const int k = m.channels();
  Variables v;
  const auto P = v.symmetric(n);
  const auto Z = v.matrix(n, p);
  const auto taus = multiplierVars(v, m);
  const auto spread = v.scalar();
  const auto sigma = v.scalar();
  lmi::LmiBuilder lmi(v);
  const auto block = [&m, n, k, P, Z, taus](const VectorXd& y) {
    const MatrixXd pv = Variables::value(y, P);
    const MatrixXd t = multiplierMatrix(m, values(y, taus));
    const MatrixXd pe = pv * m.E;
    MatrixXd blk(n + k, n + k);
    blk << he(pv * m.A - Variables::value(y, Z) * m.C) + m.G.transpose() * t * m.G, pe, pe.transpose(), -t;
    return blk;
  };
  requireBetween(lmi, block, metric, spread);
  requireGainAtMost(lmi, P, Z, sigma, maxGain, eps);
  requireMultipliersPositive(lmi, taus, eps);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, spread); });

  SectorObserver out;
  out.solve = solver.solve(lmi.problem(), options);
  if (solved(out.solve)) {
    out.P = Variables::value(out.solve.y, P);
    out.L = out.P.inverse() * Variables::value(out.solve.y, Z);
    out.T = multiplierMatrix(m, values(out.solve.y, taus));
  }
  return out;
}

SectorController solveSectorController(const SectorModel& m, const VectorXd& metric, double maxGain, double eps,
                                       const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const auto n = static_cast<int>(m.A.rows());
  const auto inputs = static_cast<int>(m.B.cols());
  const int k = m.channels();
  Variables v;
  const auto W = v.symmetric(n);
  const auto Y = v.matrix(inputs, n);
  const auto mus = multiplierVars(v, m);
  const auto spread = v.scalar();
  const auto sigma = v.scalar();
  lmi::LmiBuilder lmi(v);
  const auto block = [&m, n, k, W, Y, mus](const VectorXd& y) {
    const MatrixXd w = Variables::value(y, W);
    const MatrixXd mu = multiplierMatrix(m, values(y, mus));
    const MatrixXd gw = m.G * w;
    MatrixXd blk(n + k, n + k);
    blk << he(m.A * w - m.B * Variables::value(y, Y)) + m.E * mu * m.E.transpose(), gw.transpose(), gw, -mu;
    return blk;
  };
  requireBetween(lmi, block, metric, spread);
  requireGainAtMost(lmi, W, Y, sigma, maxGain, eps);
  requireMultipliersPositive(lmi, mus, eps);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, spread); });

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
