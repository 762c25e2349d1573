#include "sampled/relaxed_discrete_search.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "lmi/lmi_builder.hpp"
#include "relax/multiplier_margin.hpp"

namespace obsctl::sampled {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

VectorXd values(const VectorXd& y, const std::vector<lmi::ScalarVar>& vars) {
  VectorXd out(static_cast<Eigen::Index>(vars.size()));
  for (std::size_t k = 0; k < vars.size(); ++k) out(static_cast<Eigen::Index>(k)) = Variables::value(y, vars[k]);
  return out;
}

MatrixXd symmetric(const MatrixXd& m) { return 0.5 * (m + m.transpose()); }

// P = diag(Pc, P0) and one multiplier per term; a block given a shape is that shape times one
// positive scalar, so the search over it is a line instead of n(n+1)/2 variables.
struct BlockLyapunovVars {
  BlockLyapunovVars(Variables& v, int states, Eigen::Index terms, const MatrixXd* controllerShape,
                    const MatrixXd* observerShape)
      : n(states), shapeC(controllerShape), shapeO(observerShape), Pc(v.symmetric(shapeC ? 0 : n)),
        P0(v.symmetric(shapeO ? 0 : n)), alpha(shapeC ? v.scalar() : lmi::ScalarVar{}),
        beta(shapeO ? v.scalar() : lmi::ScalarVar{}) {
    for (Eigen::Index k = 0; k < terms; ++k) dv.push_back(v.scalar());
  }
  MatrixXd p(const VectorXd& y) const {
    MatrixXd out = MatrixXd::Zero(2 * n, 2 * n);
    out.topLeftCorner(n, n) = shapeC ? MatrixXd(Variables::value(y, alpha) * *shapeC) : Variables::value(y, Pc);
    out.bottomRightCorner(n, n) = shapeO ? MatrixXd(Variables::value(y, beta) * *shapeO) : Variables::value(y, P0);
    return out;
  }
  VectorXd multipliers(const VectorXd& y) const { return values(y, dv); }
  void requirePositiveMultipliers(lmi::LmiBuilder& lmi) const {
    for (const lmi::ScalarVar& d : dv)
      lmi.requirePositiveDefinite([d](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, d)); }, 0.0);
  }
  RelaxedDiscreteSearch solve(lmi::LmiBuilder& lmi, const solver::SdpSolver& solver,
                              const solver::SdpOptions& options) const {
    RelaxedDiscreteSearch out;
    out.solve = solver.solve(lmi.problem(), options);
    if (out.solved()) {
      out.P = symmetric(p(out.solve.y));
      out.D = multipliers(out.solve.y);
    }
    return out;
  }
  int n;
  const MatrixXd* shapeC;
  const MatrixXd* shapeO;
  lmi::SymmetricVar Pc, P0;
  lmi::ScalarVar alpha, beta;
  std::vector<lmi::ScalarVar> dv;
};

}  // namespace

RelaxedDiscreteSearch findDiscreteMultiplier(const DiscreteLft& loop, const MatrixXd& P, const solver::SdpSolver& solver,
                                             const solver::SdpOptions& options) {
  const DiscreteLftDouble d = toDouble(loop);
  const Eigen::Index n2 = 2 * loop.n, nd = static_cast<Eigen::Index>(loop.terms());
  RelaxedDiscreteSearch out;
  out.P = symmetric(P);
  // R(D) = R(0) + sum_k D_k (v_k^T v_k at the top left - e e^T at the multiplier's place):
  // the fixed part once, the rest a few entries (each v_k has one nonzero).
  const MatrixXd R0 = relaxationBlock(d, out.P, VectorXd::Zero(nd), d.h);
  std::vector<Eigen::Index> at(static_cast<std::size_t>(nd));
  std::vector<double> weight(static_cast<std::size_t>(nd));
  for (Eigen::Index k = 0; k < nd; ++k) {
    Eigen::Index col = 0;
    weight[static_cast<std::size_t>(k)] = d.V.row(k).cwiseAbs().maxCoeff(&col);
    at[static_cast<std::size_t>(k)] = col;
  }
  const relax::MultiplierMargin found =
      relax::maximiseMarginOverMultipliers(R0, relax::MultiplierTerms{at, weight, 2 * n2, n2}, solver, options);
  out.solve = found.solve;
  out.D = found.D;
  return out;
}

RelaxedDiscreteSearch findDiscreteLyapunovRelaxed(const DiscreteLft& loop, const solver::SdpSolver& solver,
                                                  const solver::SdpOptions& options, const MatrixXd* shapeC,
                                                  const MatrixXd* shapeO) {
  const DiscreteLftDouble d = toDouble(loop);
  const int n = loop.n;
  const Eigen::Index n2 = 2 * n;
  // Each block free, or its shape times a variable.
  Variables v;
  const BlockLyapunovVars vars(v, n, static_cast<Eigen::Index>(loop.terms()), shapeC, shapeO);
  lmi::LmiBuilder lmi(v);
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        MatrixXd blk = relaxationBlock(d, vars.p(y), vars.multipliers(y), d.h);
        blk.topLeftCorner(n2, n2).diagonal().array() += 1.0;
        return blk;
      },
      0.0);
  if (vars.shapeC)
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, vars.alpha)); }, 1e-9);
  if (vars.shapeO)
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, vars.beta)); }, 1e-9);
  if (!vars.shapeC)
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, vars.Pc) - MatrixXd::Identity(n, n)); }, 0.0);
  if (!vars.shapeO)
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, vars.P0) - MatrixXd::Identity(n, n)); }, 0.0);
  vars.requirePositiveMultipliers(lmi);
  const VectorXd z0 = loop.z0.size() == n2 ? loop.z0 : VectorXd::Ones(n2);
  const double rho = 1e-3 * z0.squaredNorm() / static_cast<double>(n2);
  lmi.minimise([&](const VectorXd& y) {
    const MatrixXd p = vars.p(y);
    return z0.dot(p * z0) + rho * p.trace();
  });
  return vars.solve(lmi, solver, options);
}

DiscreteLft withoutCost(DiscreteLft loop) {
  loop.qt = relax::DyadicMatrix(loop.qt.rows(), loop.qt.cols());
  return loop;
}

RelaxedDiscreteSearch findDecayLyapunovRelaxed(const DiscreteLft& loop, double lambda, const solver::SdpSolver& solver,
                                               const solver::SdpOptions& options, const MatrixXd* shapeC, const MatrixXd* shapeO) {
  DiscreteLftDouble d = toDouble(loop);
  d.qt.setZero();
  Variables v;
  const BlockLyapunovVars vars(v, loop.n, static_cast<Eigen::Index>(loop.terms()), shapeC, shapeO);
  const Eigen::Index n2 = 2 * loop.n;
  lmi::LmiBuilder lmi(v);
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        const MatrixXd p = vars.p(y);
        MatrixXd blk = relaxationBlock(d, p, vars.multipliers(y), d.h);
        blk.topLeftCorner(n2, n2) += lambda * p;
        return blk;
      },
      1e-7);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(vars.p(y) - MatrixXd::Identity(n2, n2)); }, 0.0);
  vars.requirePositiveMultipliers(lmi);
  lmi.minimise([&](const VectorXd& y) { return vars.p(y).trace(); });
  return vars.solve(lmi, solver, options);
}

RateRange rangeOfRelaxedCertificate(const LftAtRate& loopAt, const MatrixXd& P, const VectorXd& D, double provenHz,
                                    double required, double minHz) {
  RateRange out;
  out.searched = false;
  out.found = true;
  out.lowestHz = provenHz;
  const DiscreteLftDouble d = toDouble(loopAt(provenHz));
  const int n2 = static_cast<int>(P.rows());
  const auto passes = [&](double h) {
    return marginEstimate(relaxationBlock(d, P, D, h), n2) > required * decreaseSizeBound(d, P, h);
  };
  const double h0 = 1.0 / provenHz;
  if (!passes(h0)) return out;
  // Bisection on log h between the proven step and the longest one tried (1 / minHz).
  double ok = h0, bad = 1.0 / minHz;
  if (passes(bad)) ok = bad;
  for (int i = 0; i < 40 && bad / ok > 1.0 + 1e-4 && ok < bad; ++i) {
    const double mid = std::sqrt(ok * bad);
    (passes(mid) ? ok : bad) = mid;
  }
  double rate = std::max(minHz, std::ceil(1.0 / ok));
  for (int tries = 0; rate < provenHz && tries < 4; ++tries) {
    if (provenDiscreteRelaxed(loopAt(rate), P, D, required)) {
      out.lowestHz = rate;
      break;
    }
    rate = std::ceil(rate + 0.25 * (provenHz - rate));
  }
  return out;
}

}  // namespace obsctl::sampled
