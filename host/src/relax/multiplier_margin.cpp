#include "relax/multiplier_margin.hpp"

#include <algorithm>

#include "lmi/lmi_builder.hpp"

namespace obsctl::relax {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

MultiplierMargin maximiseMarginOverMultipliers(const MatrixXd& R0, const MultiplierTerms& terms,
                                               const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const Eigen::Index nd = static_cast<Eigen::Index>(terms.radius.size());
  const Eigen::Index top = terms.marginRows;
  // Bounded: c is at most -R0's largest eigenvalue in the margin rows, and D at most what that allows.
  const double scale = std::max(1.0, R0.topLeftCorner(top, top).cwiseAbs().maxCoeff());
  Variables v;
  std::vector<lmi::ScalarVar> dv;
  for (Eigen::Index k = 0; k < nd; ++k) dv.push_back(v.scalar());
  const auto c = v.scalar();
  lmi::LmiBuilder lmi(v);
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        MatrixXd blk = R0;
        for (Eigen::Index k = 0; k < nd; ++k) {
          const std::size_t kk = static_cast<std::size_t>(k);
          const double dk = Variables::value(y, dv[kk]);
          blk(terms.column[kk], terms.column[kk]) += dk * terms.radius[kk] * terms.radius[kk];
          blk(terms.firstMultiplier + k, terms.firstMultiplier + k) = -dk;
        }
        blk.topLeftCorner(top, top).diagonal().array() += Variables::value(y, c);
        return blk;
      },
      0.0);
  for (const lmi::ScalarVar& d : dv)
    lmi.requirePositiveDefinite([d](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, d)); }, 0.0);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, scale - Variables::value(y, c)); }, 0.0);
  lmi.minimise([&](const VectorXd& y) { return -Variables::value(y, c); });
  MultiplierMargin out;
  out.solve = solver.solve(lmi.problem(), options);
  if (out.solved()) {
    out.D.resize(nd);
    for (Eigen::Index k = 0; k < nd; ++k) out.D(k) = Variables::value(out.solve.y, dv[static_cast<std::size_t>(k)]);
  }
  return out;
}

}  // namespace obsctl::relax
