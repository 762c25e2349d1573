#include "relax/relaxed_lmis.hpp"

#include <Eigen/Sparse>
#include <algorithm>
#include <vector>

#include "lmi/lmi_builder.hpp"
#include "relax/lft.hpp"
#include "relax/multiplier_margin.hpp"

namespace obsctl::relax {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;
using Sparse = Eigen::SparseMatrix<double>;

MatrixXd eye(Eigen::Index n) { return MatrixXd::Identity(n, n); }
MatrixXd he(const MatrixXd& x) { return x + x.transpose(); }

// [[l s I, X^T], [X, l s I]] >= 0  <=>  ||X||_2 <= l s.
MatrixXd normBound(const MatrixXd& x, double ls) {
  MatrixXd out(x.rows() + x.cols(), x.rows() + x.cols());
  out << ls * eye(x.cols()), x.transpose(), x, ls * eye(x.rows());
  return out;
}

// The builder evaluates each block once per decision variable, with one variable set: a
// sparse view makes each such evaluation cost the block's size, not a dense product.
Sparse sparse(const MatrixXd& m) { return m.sparseView(); }

std::vector<double> diagonalValues(const VectorXd& y, const std::vector<lmi::ScalarVar>& vars) {
  std::vector<double> out;
  for (const auto& v : vars) out.push_back(Variables::value(y, v));
  return out;
}

// margin diag(metric) in the top-left `copies` x n part of a block: the original-coordinate
// strictness (synth::DesignData::margin).
VectorXd marginDiagonal(const synth::DesignData& data, int copies) {
  VectorXd out(copies * data.metric.size());
  for (int k = 0; k < copies; ++k) out.segment(k * data.metric.size(), data.metric.size()) = data.margin * data.metric;
  return out;
}

}  // namespace

RelaxedController solveControllerRelaxed(const synth::DesignData& data, const solver::SdpSolver& solver,
                                         const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const Eigen::Index m = poly.B.cols();
  synth::CostWeight weight;
  weight.Mplus = data.Mplus;
  const MatrixXd F = weight.factor();
  const Eigen::Index r = F.rows();
  const std::vector<Uncertain> ent = uncertainEntries(poly.fCoords);
  const Eigen::Index q = static_cast<Eigen::Index>(ent.size());
  const MatrixXd Am = centre(poly.A, poly.fCoords);
  const Eigen::Index extra = data.margin > 0.0 ? n : 0;
  const VectorXd marginRoot = (data.margin * data.metric).cwiseSqrt();

  Variables v;
  const auto W = v.symmetric(static_cast<int>(n));
  const auto Y = v.matrix(static_cast<int>(m), static_cast<int>(n));
  const auto s = v.scalar();
  const auto t = v.scalar();
  std::vector<lmi::ScalarVar> lambda;
  for (Eigen::Index k = 0; k < q; ++k) lambda.push_back(v.scalar());
  lmi::LmiBuilder lmi(v);
  // With Pc = W^-1, the Pc-form relaxation times diag(W, I) on both sides, its F^T D F
  // and Pc E D^-1 E^T Pc terms become W F^T D F W and E lambda E^T (lambda = D^-1); the
  // first is a Schur row [F W, -lambda]. Like step 1's vertex blocks, the cost and margin
  // terms are Schur rows too.
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        const MatrixXd w = Variables::value(y, W);
        const MatrixXd yk = Variables::value(y, Y);
        const std::vector<double> lam = diagonalValues(y, lambda);
        const Sparse ws = sparse(w);
        const Sparse ys = sparse(yk);
        const Eigen::Index size = n + r + q + extra;
        MatrixXd blk = MatrixXd::Zero(size, size);
        MatrixXd top = MatrixXd(Am * ws) - MatrixXd(poly.B * ys);
        top = he(top) + 2 * data.mu * w;
        for (Eigen::Index k = 0; k < q; ++k) top(ent[static_cast<std::size_t>(k)].row, ent[static_cast<std::size_t>(k)].row) += lam[static_cast<std::size_t>(k)];
        blk.topLeftCorner(n, n) = top;
        MatrixXd zc(n + m, n);
        zc << w, -yk;
        const MatrixXd fz = F * zc;
        blk.block(n, 0, r, n) = fz;
        blk.block(0, n, n, r) = fz.transpose();
        blk.block(n, n, r, r) = -eye(r);
        for (Eigen::Index k = 0; k < q; ++k) {
          const Uncertain& u = ent[static_cast<std::size_t>(k)];
          blk.block(n + r + k, 0, 1, n) = u.radius * w.row(u.col);
          blk.block(0, n + r + k, n, 1) = u.radius * w.row(u.col).transpose();
          blk(n + r + k, n + r + k) = -lam[static_cast<std::size_t>(k)];
        }
        if (extra > 0) {
          const MatrixXd gw = marginRoot.asDiagonal() * w;
          blk.block(n + r + q, 0, n, n) = gw;
          blk.block(0, n + r + q, n, n) = gw.transpose();
          blk.block(n + r + q, n + r + q, n, n) = -eye(n);
        }
        return blk;
      },
      data.eps);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, W) - Variables::value(y, s) * eye(n)); }, 0.0);
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) { return normBound(Variables::value(y, Y), data.maxGainK * Variables::value(y, s)); }, 0.0);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, data.eps);
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) {
        MatrixXd blk(n + 1, n + 1);
        blk << Variables::value(y, t), data.x0.transpose(), data.x0, Variables::value(y, W);
        return blk;
      },
      0.0);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, t); });

  RelaxedController out;
  out.outcome.solve = solver.solve(lmi.problem(), options);
  if (out.outcome.ok()) {
    const VectorXd& y = out.outcome.solve.y;
    out.W = Variables::value(y, W);
    out.K = Variables::value(y, Y) * out.W.inverse();
    out.multiplier.resize(q);
    for (Eigen::Index k = 0; k < q; ++k) out.multiplier(k) = 1.0 / Variables::value(y, lambda[static_cast<std::size_t>(k)]);
  }
  return out;
}

RelaxedObserver solveObserverRelaxed(const synth::DesignData& data, const MatrixXd& K, const solver::SdpSolver& solver,
                                     const solver::SdpOptions& options, const MatrixXd* pcShape) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const Eigen::Index m = poly.B.cols();
  const Eigen::Index p = poly.C.rows();
  const std::vector<Uncertain> fe = uncertainEntries(poly.fCoords);
  const std::vector<Uncertain> ge = uncertainEntries(poly.gCoords);
  const Eigen::Index q = static_cast<Eigen::Index>(fe.size());
  const Eigen::Index rg = static_cast<Eigen::Index>(ge.size());
  const Eigen::Index nd = 2 * q + rg;
  const MatrixXd Am = centre(poly.A, poly.fCoords);
  const MatrixXd Cm = centre(poly.C, poly.gCoords);
  const MatrixXd BK = poly.B * K;
  const MatrixXd Acl = Am - BK;
  MatrixXd T = MatrixXd::Zero(n + m, 2 * n);  // [x; u] = T [x; e]
  T.topLeftCorner(n, n) = eye(n);
  T.bottomLeftCorner(m, n) = -K;
  T.bottomRightCorner(m, n) = K;
  const MatrixXd Qt = T.transpose() * data.Mplus * T;
  const VectorXd margin = data.margin > 0.0 ? marginDiagonal(data, 2) : VectorXd::Zero(2 * n);

  Variables v;
  // With a shape, Pc = alpha * shape: one variable instead of n (n + 1) / 2.
  const auto Pc = v.symmetric(pcShape != nullptr ? 0 : static_cast<int>(n));
  const lmi::ScalarVar alpha = pcShape != nullptr ? v.scalar() : lmi::ScalarVar{};
  const auto pcValue = [&](const VectorXd& y) {
    return pcShape != nullptr ? MatrixXd(Variables::value(y, alpha) * *pcShape) : Variables::value(y, Pc);
  };
  const auto P0 = v.symmetric(static_cast<int>(n));
  const auto Z = v.matrix(static_cast<int>(n), static_cast<int>(p));
  const auto s = v.scalar();
  std::vector<lmi::ScalarVar> dv;
  for (Eigen::Index k = 0; k < nd; ++k) dv.push_back(v.scalar());
  lmi::LmiBuilder lmi(v);
  lmi.requireNegativeDefinite(
      [&](const VectorXd& y) {
        const MatrixXd pc = pcValue(y);
        const MatrixXd p0 = Variables::value(y, P0);
        const MatrixXd z = Variables::value(y, Z);
        const std::vector<double> d = diagonalValues(y, dv);
        const Sparse pcs = sparse(pc), p0s = sparse(p0), zs = sparse(z);
        const Eigen::Index size = 2 * n + nd;
        MatrixXd blk = MatrixXd::Zero(size, size);
        const MatrixXd pcBK = pcs * BK;
        blk.topLeftCorner(n, n) = he(MatrixXd(pcs * Acl)) + 2 * data.mu * pc;
        blk.block(0, n, n, n) = pcBK;
        blk.block(n, 0, n, n) = pcBK.transpose();
        blk.block(n, n, n, n) = he(MatrixXd(p0s * Am) - MatrixXd(zs * Cm)) + 2 * data.mu * p0;
        blk.topLeftCorner(2 * n, 2 * n) += Qt;
        blk.topLeftCorner(2 * n, 2 * n).diagonal() += margin;
        // V^T D V: each varying entry's row of V has one nonzero, radius at its column.
        for (Eigen::Index k = 0; k < q; ++k) {
          const Uncertain& u = fe[static_cast<std::size_t>(k)];
          const double dc = d[static_cast<std::size_t>(k)], dd = d[static_cast<std::size_t>(q + k)];
          blk(u.col, u.col) += dc * u.radius * u.radius;
          blk(n + u.col, n + u.col) += dd * u.radius * u.radius;
          blk.block(0, 2 * n + k, n, 1) = pc.col(u.row);
          blk.block(n, 2 * n + q + k, n, 1) = p0.col(u.row);
        }
        for (Eigen::Index k = 0; k < rg; ++k) {
          const Uncertain& u = ge[static_cast<std::size_t>(k)];
          blk(n + u.col, n + u.col) += d[static_cast<std::size_t>(2 * q + k)] * u.radius * u.radius;
          blk.block(n, 2 * n + 2 * q + k, n, 1) = -z.col(u.row);
        }
        blk.bottomLeftCorner(nd, 2 * n) = blk.topRightCorner(2 * n, nd).transpose();
        for (Eigen::Index k = 0; k < nd; ++k) blk(2 * n + k, 2 * n + k) = -d[static_cast<std::size_t>(k)];
        return blk;
      },
      data.eps);
  if (pcShape != nullptr)
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, alpha)); }, data.eps);
  else
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, Pc); }, data.eps);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, P0) - Variables::value(y, s) * eye(n)); }, 0.0);
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) { return normBound(Variables::value(y, Z), data.maxGainL * Variables::value(y, s)); }, 0.0);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, data.eps);
  // V(0) sees Pc and P0 only along x0 and e0; in every other direction the optimum is
  // degenerate, and the interior point ends wherever it stops, with blocks up to 1e5 times
  // larger than V(0) needs (the chain of 8), whose relative margin is then too thin to
  // prove. A trace term of 1e-3 of V(0)'s own weight per state keeps them bounded.
  const double rho = 1e-3 * (data.x0.squaredNorm() + data.e0.squaredNorm()) / static_cast<double>(2 * n);
  lmi.minimise([&](const VectorXd& y) {
    const MatrixXd pc = pcValue(y), p0 = Variables::value(y, P0);
    return data.x0.dot(pc * data.x0) + data.e0.dot(p0 * data.e0) + rho * (pc.trace() + p0.trace());
  });

  RelaxedObserver out;
  out.outcome.solve = solver.solve(lmi.problem(), options);
  if (out.outcome.ok()) {
    const VectorXd& y = out.outcome.solve.y;
    out.Pc = pcValue(y);
    out.P0 = Variables::value(y, P0);
    out.L = out.P0.inverse() * Variables::value(y, Z);
    out.multiplier.resize(nd);
    for (Eigen::Index k = 0; k < nd; ++k) out.multiplier(k) = Variables::value(y, dv[static_cast<std::size_t>(k)]);
  }
  return out;
}

Eigen::VectorXd findAugmentedMultiplier(const synth::DesignData& data, const MatrixXd& K, const MatrixXd& L, const MatrixXd& Pc,
                                        const MatrixXd& P0, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const Eigen::Index m = poly.B.cols();
  const std::vector<Uncertain> fe = uncertainEntries(poly.fCoords);
  const std::vector<Uncertain> ge = uncertainEntries(poly.gCoords);
  const Eigen::Index q = static_cast<Eigen::Index>(fe.size());
  const Eigen::Index nd = 2 * q + static_cast<Eigen::Index>(ge.size());
  const MatrixXd Am = centre(poly.A, poly.fCoords), Cm = centre(poly.C, poly.gCoords);
  const MatrixXd BK = poly.B * K, Z = P0 * L;
  MatrixXd T = MatrixXd::Zero(n + m, 2 * n);
  T.topLeftCorner(n, n) = eye(n);
  T.bottomLeftCorner(m, n) = -K;
  T.bottomRightCorner(m, n) = K;
  // R(D) = [[N + V^T D V, U], [U^T, -D]] as N's part and U, both fixed.
  MatrixXd N(2 * n, 2 * n);
  N << he(Pc * (Am - BK)) + 2 * data.mu * Pc, Pc * BK, (Pc * BK).transpose(), he(P0 * Am - Z * Cm) + 2 * data.mu * P0;
  N += T.transpose() * data.Mplus * T;
  MatrixXd U = MatrixXd::Zero(2 * n, nd);
  std::vector<Eigen::Index> vCol(static_cast<std::size_t>(nd));
  std::vector<double> vRadius(static_cast<std::size_t>(nd));
  for (Eigen::Index k = 0; k < q; ++k) {
    const Uncertain& u = fe[static_cast<std::size_t>(k)];
    U.block(0, k, n, 1) = Pc.col(u.row);
    U.block(n, q + k, n, 1) = P0.col(u.row);
    vCol[static_cast<std::size_t>(k)] = u.col;
    vCol[static_cast<std::size_t>(q + k)] = n + u.col;
    vRadius[static_cast<std::size_t>(k)] = vRadius[static_cast<std::size_t>(q + k)] = u.radius;
  }
  for (std::size_t k = 0; k < ge.size(); ++k) {
    const Eigen::Index at = 2 * q + static_cast<Eigen::Index>(k);
    U.block(n, at, n, 1) = -Z.col(ge[k].row);
    vCol[static_cast<std::size_t>(at)] = n + ge[k].col;
    vRadius[static_cast<std::size_t>(at)] = ge[k].radius;
  }
  MatrixXd R0 = MatrixXd::Zero(2 * n + nd, 2 * n + nd);
  R0.topLeftCorner(2 * n, 2 * n) = N;
  R0.topRightCorner(2 * n, nd) = U;
  R0.bottomLeftCorner(nd, 2 * n) = U.transpose();
  return maximiseMarginOverMultipliers(R0, MultiplierTerms{vCol, vRadius, 2 * n, 2 * n}, solver, options).D;
}

// In solver coordinates (synth::Scaling: x = D xs, t = tau ts) a varying entry (i, j) of
// df/dx enters U through a column of Ps = D P D, i.e. d_i times the original column, and V
// with radius tau d_j / d_i; matching both terms of the lemma gives D_orig = tau D_s / d_i^2.
// An entry of dg/dx enters through Zs = tau D Z (factor tau) with radius d_j: D_orig = D_s / tau.
Eigen::VectorXd controllerMultiplierBack(const synth::Scaling& s, const Polytope& original, const Eigen::VectorXd& d) {
  Eigen::VectorXd out = d;
  for (std::size_t k = 0; k < original.fCoords.size(); ++k) {
    const double di = s.d(original.fCoords[k].row);
    out(static_cast<Eigen::Index>(k)) = s.tau * d(static_cast<Eigen::Index>(k)) / (di * di);
  }
  return out;
}

Eigen::VectorXd augmentedMultiplierBack(const synth::Scaling& s, const Polytope& original, const Eigen::VectorXd& d) {
  Eigen::VectorXd out = d;
  const std::size_t q = original.fCoords.size();
  for (std::size_t k = 0; k < q; ++k) {
    const double di = s.d(original.fCoords[k].row);
    out(static_cast<Eigen::Index>(k)) = s.tau * d(static_cast<Eigen::Index>(k)) / (di * di);
    out(static_cast<Eigen::Index>(q + k)) = s.tau * d(static_cast<Eigen::Index>(q + k)) / (di * di);
  }
  for (std::size_t k = 0; k < original.gCoords.size(); ++k)
    out(static_cast<Eigen::Index>(2 * q + k)) = d(static_cast<Eigen::Index>(2 * q + k)) / s.tau;
  return out;
}

}  // namespace obsctl::relax
