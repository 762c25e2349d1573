#include "synth/synthesis.hpp"

#include "lmi/lmi_builder.hpp"

#include <sstream>
#include <vector>

namespace obsctl::synth {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

MatrixXd he(const MatrixXd& x) { return x + x.transpose(); }

// With the gains fixed, every search below is homogeneous in the Lyapunov matrices (up to
// the fixed cost term, which scaling P makes negligible), so "<= -I" is as feasible as
// "< 0" and leaves a margin that survives rounding, unlike a minimal eps.
constexpr double kAuditMargin = 1.0;
MatrixXd eye(Eigen::Index n) { return MatrixXd::Identity(n, n); }

// [[l s I_p, X^T], [X, l s I_r]] >= 0  <=>  ||X||_2 <= l s.
MatrixXd normBound(const MatrixXd& x, double ls) {
  const Eigen::Index r = x.rows();
  const Eigen::Index c = x.cols();
  MatrixXd out(r + c, r + c);
  out << ls * eye(c), x.transpose(), x, ls * eye(r);
  return out;
}

// T = [[I, 0], [-K, K]] maps [x; e] to [x; u] for u = -K xhat = -K x + K e.
MatrixXd costMap(const MatrixXd& K) {
  const Eigen::Index n = K.cols();
  const Eigen::Index m = K.rows();
  MatrixXd t = MatrixXd::Zero(n + m, 2 * n);
  t.topLeftCorner(n, n) = eye(n);
  t.bottomLeftCorner(m, n) = -K;
  t.bottomRightCorner(m, n) = K;
  return t;
}

StepOutcome run(const lmi::LmiBuilder& lmi, const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  StepOutcome out;
  out.solve = solver.solve(lmi.problem(), options);
  return out;
}

// Every vertex (a_c, a_o, b) of step 2: the controller's and the observer's mean-value
// points are different, so they get independent coordinates (docs/method.md, Independent parameters).
template <class Fn>
void forEachAugmentedVertex(const Polytope& poly, Fn fn) {
  for (int ac = 0; ac < poly.fVertexCount(); ++ac)
    for (int ao = 0; ao < poly.fVertexCount(); ++ao)
      for (int b = 0; b < poly.gVertexCount(); ++b)
        fn(poly.vertexA(static_cast<unsigned>(ac)), poly.vertexA(static_cast<unsigned>(ao)),
           poly.vertexG(static_cast<unsigned>(b)));
}

// The data every step-2-shaped LMI shares for a fixed K.
struct FixedController {
  MatrixXd Qt;  // T^T M+ T
  MatrixXd BK;
};
FixedController fixedController(const DesignData& data, const MatrixXd& K) {
  const MatrixXd T = costMap(K);
  return {T.transpose() * data.Mplus * T, data.poly.B * K};
}

// V(0) = x0^T Pc x0 + e0^T P0 e0: the cost bound both step 2 and the audit minimise.
lmi::AffineScalar initialCost(const DesignData& data, lmi::SymmetricVar Pc, lmi::SymmetricVar P0) {
  return [&data, Pc, P0](const VectorXd& y) {
    return data.x0.dot(Variables::value(y, Pc) * data.x0) + data.e0.dot(Variables::value(y, P0) * data.e0);
  };
}

MatrixXd augmentedBlock(const MatrixXd& Pc, const MatrixXd& P0, const MatrixXd& PcAcl, const MatrixXd& PcBK,
                        const MatrixXd& P0Ao, const MatrixXd& Qt, double mu) {
  const Eigen::Index n = Pc.rows();
  MatrixXd blk(2 * n, 2 * n);
  blk << he(PcAcl) + 2 * mu * Pc, PcBK, PcBK.transpose(), he(P0Ao) + 2 * mu * P0;
  return blk + Qt;
}

// margin diag(metric, metric): step 2's block plus this <= 0 is the augmented block in the
// original coordinates <= -margin I (see DesignData::margin).
MatrixXd marginMatrix(const DesignData& data) {
  const Eigen::Index n = data.poly.A.rows();
  if (data.margin <= 0.0) return MatrixXd::Zero(2 * n, 2 * n);
  Eigen::VectorXd diag(2 * n);
  diag << data.metric, data.metric;
  return data.margin * MatrixXd(diag.asDiagonal());
}

}  // namespace

ControllerSolution solveController(const DesignData& data, const solver::SdpSolver& solver,
                                   const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const Eigen::Index m = poly.B.cols();
  CostWeight weight;
  weight.Mplus = data.Mplus;
  const MatrixXd F = weight.factor();
  const Eigen::Index r = F.rows();

  Variables v;
  const auto W = v.symmetric(static_cast<int>(n));
  const auto Y = v.matrix(static_cast<int>(m), static_cast<int>(n));
  const auto s = v.scalar();
  const auto t = v.scalar();
  lmi::LmiBuilder lmi(v);
  for (int mask = 0; mask < poly.fVertexCount(); ++mask) {
    const MatrixXd Av = poly.vertexA(static_cast<unsigned>(mask));
    lmi.requireNegativeDefinite(
        [&, Av](const VectorXd& y) {
          const MatrixXd w = Variables::value(y, W);
          const MatrixXd yk = Variables::value(y, Y);
          MatrixXd zc(n + m, n);
          zc << w, -yk;
          const MatrixXd fz = F * zc;
          // With a margin, a third row/column [G W, 0, -I] adds margin W diag(metric) W to
          // the Schur complement: W^-1 (that) W^-1 = margin diag(metric), i.e. the state-feedback
          // block in the original coordinates is <= -margin I (see DesignData::margin).
          const Eigen::Index extra = data.margin > 0.0 ? n : 0;
          MatrixXd blk = MatrixXd::Zero(n + r + extra, n + r + extra);
          blk.topLeftCorner(n, n) = he(Av * w - poly.B * yk) + 2 * data.mu * w;
          blk.block(n, 0, r, n) = fz;
          blk.block(0, n, n, r) = fz.transpose();
          blk.block(n, n, r, r) = -eye(r);
          if (extra > 0) {
            const MatrixXd gw = (data.margin * data.metric).cwiseSqrt().asDiagonal() * w;
            blk.block(n + r, 0, n, n) = gw;
            blk.block(0, n + r, n, n) = gw.transpose();
            blk.block(n + r, n + r, n, n) = -eye(n);
          }
          return blk;
        },
        data.eps);
  }
  // ||K|| = ||Y W^-1|| <= ||Y|| / s <= k when W >= s I and ||Y|| <= k s.
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, W) - Variables::value(y, s) * eye(n)); }, 0.0);
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) { return normBound(Variables::value(y, Y), data.maxGainK * Variables::value(y, s)); }, 0.0);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, data.eps);
  // t >= x0^T W^-1 x0: the state-feedback cost bound from x0.
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) {
        MatrixXd blk(n + 1, n + 1);
        blk << Variables::value(y, t), data.x0.transpose(), data.x0, Variables::value(y, W);
        return blk;
      },
      0.0);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, t); });

  ControllerSolution out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) {
    out.W = Variables::value(out.outcome.solve.y, W);
    out.K = Variables::value(out.outcome.solve.y, Y) * out.W.inverse();
  }
  return out;
}

ObserverSolution solveObserver(const DesignData& data, const MatrixXd& K, const solver::SdpSolver& solver,
                               const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const Eigen::Index p = poly.C.rows();
  const FixedController fixed = fixedController(data, K);
  const MatrixXd& Qt = fixed.Qt;
  const MatrixXd& BK = fixed.BK;

  Variables v;
  const auto Pc = v.symmetric(static_cast<int>(n));
  const auto P0 = v.symmetric(static_cast<int>(n));
  const auto Z = v.matrix(static_cast<int>(n), static_cast<int>(p));
  const auto s = v.scalar();
  lmi::LmiBuilder lmi(v);
  forEachAugmentedVertex(poly, [&](const MatrixXd& Ac, const MatrixXd& Ao, const MatrixXd& G) {
    const MatrixXd Acl = Ac - BK;
    lmi.requireNegativeDefinite(
        [&, Acl, Ao, G](const VectorXd& y) {
          const MatrixXd pc = Variables::value(y, Pc);
          const MatrixXd p0 = Variables::value(y, P0);
          const MatrixXd z = Variables::value(y, Z);
          return MatrixXd(augmentedBlock(pc, p0, pc * Acl, pc * BK, p0 * Ao - z * G, Qt, data.mu) + marginMatrix(data));
        },
        data.eps);
  });
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, Pc); }, data.eps);
  // ||L|| = ||P0^-1 Z|| <= ||Z|| / s <= l when P0 >= s I and ||Z|| <= l s.
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, P0) - Variables::value(y, s) * eye(n)); }, 0.0);
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) { return normBound(Variables::value(y, Z), data.maxGainL * Variables::value(y, s)); }, 0.0);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, data.eps);
  lmi.minimise(initialCost(data, Pc, P0));

  ObserverSolution out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) {
    out.Pc = Variables::value(out.outcome.solve.y, Pc);
    out.P0 = Variables::value(out.outcome.solve.y, P0);
    out.L = out.P0.inverse() * Variables::value(out.outcome.solve.y, Z);
  }
  return out;
}

ObserverSolution findLyapunov(const DesignData& data, const MatrixXd& K, const MatrixXd& L,
                              const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const FixedController fixed = fixedController(data, K);
  const MatrixXd& Qt = fixed.Qt;
  const MatrixXd& BK = fixed.BK;

  Variables v;
  const auto Pc = v.symmetric(static_cast<int>(n));
  const auto P0 = v.symmetric(static_cast<int>(n));
  lmi::LmiBuilder lmi(v);
  forEachAugmentedVertex(poly, [&](const MatrixXd& Ac, const MatrixXd& Ao, const MatrixXd& G) {
    const MatrixXd Acl = Ac - BK;
    const MatrixXd Aol = Ao - L * G;
    lmi.requireNegativeDefinite(
        [&, Acl, Aol](const VectorXd& y) {
          const MatrixXd pc = Variables::value(y, Pc);
          const MatrixXd p0 = Variables::value(y, P0);
          return augmentedBlock(pc, p0, pc * Acl, pc * BK, p0 * Aol, Qt, data.mu);
        },
        kAuditMargin);
  });
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, Pc); }, data.eps);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, P0); }, data.eps);
  lmi.minimise(initialCost(data, Pc, P0));
  ObserverSolution out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) {
    out.Pc = Variables::value(out.outcome.solve.y, Pc);
    out.P0 = Variables::value(out.outcome.solve.y, P0);
    out.L = L;
  }
  return out;
}

LyapunovSearch findControllerLyapunov(const DesignData& data, const MatrixXd& K, const solver::SdpSolver& solver,
                                      const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  const Eigen::Index m = poly.B.cols();
  MatrixXd ik(n + m, n);
  ik << eye(n), -K;
  const MatrixXd cross = ik.transpose() * data.Mplus * ik;
  Variables v;
  const auto Pc = v.symmetric(static_cast<int>(n));
  lmi::LmiBuilder lmi(v);
  for (int mask = 0; mask < poly.fVertexCount(); ++mask) {
    const MatrixXd Acl = poly.vertexA(static_cast<unsigned>(mask)) - poly.B * K;
    lmi.requireNegativeDefinite(
        [&, Acl](const VectorXd& y) {
          const MatrixXd pc = Variables::value(y, Pc);
          return MatrixXd(he(pc * Acl) + 2 * data.mu * pc + cross);
        },
        kAuditMargin);
  }
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, Pc); }, data.eps);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, Pc).trace(); });
  LyapunovSearch out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) out.P = Variables::value(out.outcome.solve.y, Pc);
  return out;
}

LyapunovSearch findObserverLyapunov(const DesignData& data, const MatrixXd& L, const solver::SdpSolver& solver,
                                    const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows();
  Variables v;
  const auto P0 = v.symmetric(static_cast<int>(n));
  lmi::LmiBuilder lmi(v);
  for (int ao = 0; ao < poly.fVertexCount(); ++ao)
    for (int b = 0; b < poly.gVertexCount(); ++b) {
      const MatrixXd Aol = poly.vertexA(static_cast<unsigned>(ao)) - L * poly.vertexG(static_cast<unsigned>(b));
      lmi.requireNegativeDefinite(
          [&, Aol](const VectorXd& y) {
            const MatrixXd p0 = Variables::value(y, P0);
            return MatrixXd(he(p0 * Aol) + 2 * data.mu * p0);
          },
          kAuditMargin);
    }
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, P0); }, data.eps);
  lmi.minimise([&](const VectorXd& y) { return Variables::value(y, P0).trace(); });
  LyapunovSearch out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) out.P = Variables::value(out.outcome.solve.y, P0);
  return out;
}

namespace {

// Largest |eigenvalue| of the vertex blocks in the original coordinates (double: it only
// sizes a constraint, the exact check is elsewhere).
double largestBlock(const std::vector<MatrixXd>& blocks) {
  double out = 0.0;
  for (const MatrixXd& b : blocks)
    out = std::max(out, Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (b + b.transpose()), Eigen::EigenvaluesOnly)
                            .eigenvalues()
                            .cwiseAbs()
                            .maxCoeff());
  return out;
}

std::vector<MatrixXd> controllerBlocks(const DesignData& data, const MatrixXd& K, const MatrixXd& Pc) {
  const Eigen::Index n = data.poly.A.rows();
  MatrixXd ik(n + K.rows(), n);
  ik << eye(n), -K;
  const MatrixXd cross = ik.transpose() * data.Mplus * ik;
  std::vector<MatrixXd> out;
  for (int mask = 0; mask < data.poly.fVertexCount(); ++mask)
    out.push_back(he(Pc * (data.poly.vertexA(static_cast<unsigned>(mask)) - data.poly.B * K)) + 2 * data.mu * Pc + cross);
  return out;
}

std::vector<MatrixXd> augmentedBlocks(const DesignData& data, const MatrixXd& K, const MatrixXd& L, const MatrixXd& Pc,
                                      const MatrixXd& P0) {
  const FixedController fixed = fixedController(data, K);
  std::vector<MatrixXd> out;
  forEachAugmentedVertex(data.poly, [&](const MatrixXd& Ac, const MatrixXd& Ao, const MatrixXd& G) {
    out.push_back(augmentedBlock(Pc, P0, Pc * (Ac - fixed.BK), Pc * fixed.BK, P0 * (Ao - L * G), fixed.Qt, data.mu));
  });
  return out;
}

MatrixXd metricMatrix(const DesignData& data, int copies) {
  Eigen::VectorXd diag(copies * data.metric.size());
  for (int k = 0; k < copies; ++k) diag.segment(k * data.metric.size(), data.metric.size()) = data.metric;
  return diag.asDiagonal();
}

}  // namespace

// With the gains fixed every vertex block is affine in the Lyapunov matrices, so both
// bounds below are LMIs: maximise c subject to -size I <= block <= -c I in the original
// coordinates (metric = the map from solver coordinates, see DesignData::margin). A
// cost-optimal solve sits on the boundary (margin ~ eps, absolute, in solver coordinates);
// this moves the certificate to the centre, which is what the exact check's relative
// margin (c / ||block||_F >= c / (sqrt(dim) size)) measures.
//
// The ratio c / size is what counts, and it is quasi-convex, not linear. The one term of a
// block that is not linear in the Lyapunov matrices is the fixed cost term (M+); written
// as tau times it, with tau a variable, every constraint is homogeneous in (P, tau, c), and
// so is the cost cap as V(0)(P) <= cap tau and the strictness as P >= eps tau. With size
// fixed, maximising c is then maximising c / size over every scale of P at once, and P /
// tau is the certificate (tau > 0: the cap forces it, V(0) of a P > 0 being positive).
// One solve replaces a search over a few size bounds.
// The reported cost bound (step 2's V(0)) may grow by at most twice in a re-centring
// (maximising the margin alone drove the chain of 3's bound from 9e-3 to 8.8e3); the LMI's
// cap sits 0.5% below, so the interior point's tolerance cannot carry it past. Step 1's
// x0^T Pc x0 bounds nothing that is reported (its Pc only proves K) and keeps the cap of
// 2: at gamma = 33300 (Table I) a cap of 1.99 left its margin at 8.7e-10 relative, 10 left
// it unproven, and 2 proves 1.1e-9 (the solve works at its accuracy floor there).
constexpr double kCentringCostFactor = 1.99;
constexpr double kControllerCentringCostFactor = 2.0;

LyapunovSearch centreControllerLyapunov(const DesignData& data, const MatrixXd& K, double size, double costCap,
                                        const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const Eigen::Index n = data.poly.A.rows();
  MatrixXd ik(n + K.rows(), n);
  ik << eye(n), -K;
  const MatrixXd cross = ik.transpose() * data.Mplus * ik;
  Variables v;
  const auto Pc = v.symmetric(static_cast<int>(n));
  const auto c = v.scalar();
  const auto tau = v.scalar();
  lmi::LmiBuilder lmi(v);
  const MatrixXd metric = metricMatrix(data, 1);
  for (int mask = 0; mask < data.poly.fVertexCount(); ++mask) {
    const MatrixXd Acl = data.poly.vertexA(static_cast<unsigned>(mask)) - data.poly.B * K;
    const auto block = [&, Acl](const VectorXd& y) {
      const MatrixXd pc = Variables::value(y, Pc);
      return MatrixXd(he(pc * Acl) + 2 * data.mu * pc + Variables::value(y, tau) * cross);
    };
    lmi.requireNegativeDefinite([&, block](const VectorXd& y) { return MatrixXd(block(y) + Variables::value(y, c) * metric); },
                                0.0);
    lmi.requirePositiveDefinite([&, block](const VectorXd& y) { return MatrixXd(block(y) + size * metric); }, 0.0);
  }
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) { return MatrixXd(Variables::value(y, Pc) - data.eps * Variables::value(y, tau) * eye(n)); }, 0.0);
  lmi.requirePositiveDefinite(
      [&](const VectorXd& y) {
        return MatrixXd::Constant(1, 1, costCap * Variables::value(y, tau) - data.x0.dot(Variables::value(y, Pc) * data.x0));
      },
      0.0);
  lmi.minimise([&](const VectorXd& y) { return -Variables::value(y, c); });
  LyapunovSearch out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) {
    const double t = Variables::value(out.outcome.solve.y, tau);
    if (!(t > 0.0)) {
      out.outcome.solve.status = solver::SdpStatus::NumericalFailure;
      out.outcome.solve.message = "re-centring ended at tau = " + std::to_string(t) + ", no certificate to scale back";
    } else {
      out.P = Variables::value(out.outcome.solve.y, Pc) / t;
    }
  }
  return out;
}

// With freeL, L is a variable too (Z = P0 L, the gain bound as in step 2, homogeneous
// already): the second solve of step 2 for the same K. The blocks stay affine in
// (Pc, P0, Z, tau).
ObserverSolution centreAugmentedLyapunov(const DesignData& data, const MatrixXd& K, const MatrixXd& L, double size,
                                         double costCap, bool freeL, const solver::SdpSolver& solver,
                                         const solver::SdpOptions& options) {
  const Eigen::Index n = data.poly.A.rows();
  const Eigen::Index p = data.poly.C.rows();
  const FixedController fixed = fixedController(data, K);
  Variables v;
  const auto Pc = v.symmetric(static_cast<int>(n));
  const auto P0 = v.symmetric(static_cast<int>(n));
  const auto c = v.scalar();
  const auto tau = v.scalar();
  // Z and the gain bound's s exist only with freeL: a variable in no constraint would make
  // the solver's Schur complement singular.
  const auto Z = v.matrix(freeL ? static_cast<int>(n) : 0, freeL ? static_cast<int>(p) : 0);
  const lmi::ScalarVar s = freeL ? v.scalar() : lmi::ScalarVar{};
  lmi::LmiBuilder lmi(v);
  const MatrixXd metric = metricMatrix(data, 2);
  const MatrixXd noCost = MatrixXd::Zero(2 * n, 2 * n);
  forEachAugmentedVertex(data.poly, [&](const MatrixXd& Ac, const MatrixXd& Ao, const MatrixXd& G) {
    const MatrixXd Acl = Ac - fixed.BK;
    const auto block = [&, Acl, Ao, G](const VectorXd& y) {
      const MatrixXd pc = Variables::value(y, Pc);
      const MatrixXd p0 = Variables::value(y, P0);
      const MatrixXd observer = freeL ? MatrixXd(p0 * Ao - Variables::value(y, Z) * G) : MatrixXd(p0 * (Ao - L * G));
      return MatrixXd(augmentedBlock(pc, p0, pc * Acl, pc * fixed.BK, observer, noCost, data.mu) +
                      Variables::value(y, tau) * fixed.Qt);
    };
    lmi.requireNegativeDefinite([&, block](const VectorXd& y) { return MatrixXd(block(y) + Variables::value(y, c) * metric); },
                                0.0);
    lmi.requirePositiveDefinite([&, block](const VectorXd& y) { return MatrixXd(block(y) + size * metric); }, 0.0);
  });
  const auto strict = [&](lmi::SymmetricVar P) {
    return [&, P](const VectorXd& y) { return MatrixXd(Variables::value(y, P) - data.eps * Variables::value(y, tau) * eye(n)); };
  };
  lmi.requirePositiveDefinite(strict(Pc), 0.0);
  lmi.requirePositiveDefinite(strict(P0), 0.0);
  if (freeL) {
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, P0) - Variables::value(y, s) * eye(n)); }, 0.0);
    lmi.requirePositiveDefinite(
        [&](const VectorXd& y) { return normBound(Variables::value(y, Z), data.maxGainL * Variables::value(y, s)); }, 0.0);
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, 0.0);
  }
  const lmi::AffineScalar cost = initialCost(data, Pc, P0);
  lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, costCap * Variables::value(y, tau) - cost(y)); },
                              0.0);
  lmi.minimise([&](const VectorXd& y) { return -Variables::value(y, c); });
  ObserverSolution out;
  out.outcome = run(lmi, solver, options);
  if (out.outcome.ok()) {
    const VectorXd& y = out.outcome.solve.y;
    const double t = Variables::value(y, tau);
    if (!(t > 0.0)) {
      out.outcome.solve.status = solver::SdpStatus::NumericalFailure;
      out.outcome.solve.message = "re-centring ended at tau = " + std::to_string(t) + ", no certificate to scale back";
    } else {
      out.Pc = Variables::value(y, Pc) / t;
      out.P0 = Variables::value(y, P0) / t;
      out.L = freeL ? MatrixXd(Variables::value(y, P0).inverse() * Variables::value(y, Z)) : L;
    }
  }
  return out;
}

bool centreLyapunov(Synthesis& design, const Spec& spec, bool controller, bool augmented, double sizeFactor,
                    const solver::SdpSolver& solver, const solver::SdpOptions& options, std::string& note, bool newL) {
  const DesignData original = makeDesignData(spec, design.poly, design.cost);
  const DesignData data = design.scaled ? design.scaling.apply(original) : original;
  const MatrixXd Ks = design.scaled ? design.scaling.gainKForward(design.K) : design.K;
  const MatrixXd Ls = design.scaled ? design.scaling.gainLForward(design.L) : design.L;
  const auto back = [&](const MatrixXd& p) { return design.scaled ? design.scaling.lyapunovBack(p) : p; };
  std::ostringstream out;
  bool changed = false;
  if (controller) {
    const double size = sizeFactor * largestBlock(controllerBlocks(original, design.K, design.PcStateFeedback));
    const double cap = kControllerCentringCostFactor * original.x0.dot(design.PcStateFeedback * original.x0);
    const LyapunovSearch c = centreControllerLyapunov(data, Ks, size, cap, solver, options);
    out << "state feedback: " << solver::toString(c.outcome.solve.status);
    if (c.outcome.ok()) {
      design.PcStateFeedback = back(c.P);
      changed = true;
    }
  }
  if (augmented) {
    const double size = sizeFactor * largestBlock(augmentedBlocks(original, design.K, design.L, design.Pc, design.P0));
    const ObserverSolution o =
        centreAugmentedLyapunov(data, Ks, Ls, size, kCentringCostFactor * design.costBound, newL, solver, options);
    out << (controller ? "; " : "") << "augmented: " << solver::toString(o.outcome.solve.status);
    if (o.outcome.ok()) {
      design.Pc = back(o.Pc);
      design.P0 = back(o.P0);
      if (newL) design.L = design.scaled ? design.scaling.gainLBack(o.L) : o.L;
      design.costBound = original.x0.dot(design.Pc * original.x0) + original.e0.dot(design.P0 * original.e0);
      changed = true;
    }
  }
  note = out.str();
  return changed;
}

// Large enough that the ratio no longer moves with it: at Table I's gamma = 33300 and
// 333300 it saturates by a cap of 100 x V(0).
constexpr double kCeilingCostFactor = 1e6;

double marginCeiling(const Synthesis& design, const Spec& spec, bool controller, const solver::SdpSolver& solver,
                     const solver::SdpOptions& options) {
  const DesignData original = makeDesignData(spec, design.poly, design.cost);
  const DesignData data = design.scaled ? design.scaling.apply(original) : original;
  const MatrixXd Ks = design.scaled ? design.scaling.gainKForward(design.K) : design.K;
  if (controller) {
    const double size = largestBlock(controllerBlocks(original, design.K, design.PcStateFeedback));
    const double cap = kCeilingCostFactor * original.x0.dot(design.PcStateFeedback * original.x0);
    const LyapunovSearch c = centreControllerLyapunov(data, Ks, size, cap, solver, options);
    return c.outcome.ok() ? std::max(-c.outcome.solve.primalObjective, -c.outcome.solve.dualObjective) / size : -1.0;
  }
  const MatrixXd Ls = design.scaled ? design.scaling.gainLForward(design.L) : design.L;
  const double size = largestBlock(augmentedBlocks(original, design.K, design.L, design.Pc, design.P0));
  const ObserverSolution o = centreAugmentedLyapunov(data, Ks, Ls, size, kCeilingCostFactor * design.costBound, true,
                                                     solver, options);
  return o.outcome.ok() ? std::max(-o.outcome.solve.primalObjective, -o.outcome.solve.dualObjective) / size : -1.0;
}

DesignData makeDesignData(const Spec& spec, const Polytope& poly, const CostWeight& cost) {
  DesignData d;
  d.poly = poly;
  d.Mplus = cost.Mplus;
  d.x0 = spec.design.x0;
  d.e0 = spec.design.x0 - spec.design.xhat0;
  d.mu = spec.design.decayRate;
  d.maxGainK = spec.design.maxGainK;
  d.maxGainL = spec.design.maxGainL;
  d.eps = spec.design.strictness;
  d.metric = Eigen::VectorXd::Ones(poly.A.rows());
  return d;
}

Synthesis synthesize(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                     const solver::SdpOptions& options, const Margins& margins) {
  Synthesis out;
  out.margins = margins;
  out.poly = poly;
  out.cost = makeCostWeight(spec.design);
  const DesignData original = makeDesignData(spec, poly, out.cost);
  out.scaling.d = Eigen::VectorXd::Ones(poly.A.rows());

  const double spread = Scaling::spread(poly);
  const std::string& mode = spec.design.scaling;
  bool scale = mode == "on" || (mode == "auto" && spread > 1e3);
  if (scale) out.scalingReason = mode == "on" ? "requested" : "entries of A span a ratio of " + std::to_string(spread);

  for (int attempt = 0; attempt < 2; ++attempt) {
    const Scaling scaling = scale ? Scaling::balance(poly) : out.scaling;
    DesignData data = scale ? scaling.apply(original) : original;
    data.margin = margins.controller;
    const ControllerSolution c = solveController(data, solver, options);
    data.margin = margins.augmented;
    out.step1 = c.outcome;
    out.step1.scaled = scale;
    out.step2 = StepOutcome{};
    if (c.outcome.ok()) {
      const ObserverSolution o = solveObserver(data, c.K, solver, options);
      out.step2 = o.outcome;
      out.step2.scaled = scale;
      if (o.outcome.ok()) {
        out.scaling = scaling;
        out.scaled = scale;
        out.K = scale ? scaling.gainKBack(c.K) : c.K;
        out.L = scale ? scaling.gainLBack(o.L) : o.L;
        out.Pc = scale ? scaling.lyapunovBack(o.Pc) : o.Pc;
        out.P0 = scale ? scaling.lyapunovBack(o.P0) : o.P0;
        const Eigen::MatrixXd wInv = 0.5 * (c.W.inverse() + c.W.inverse().transpose());
        out.PcStateFeedback = scale ? scaling.lyapunovBack(wInv) : wInv;
        out.costBound = original.x0.dot(out.Pc * original.x0) + original.e0.dot(out.P0 * original.e0);
        return out;
      }
    }
    if (scale || mode != "auto") break;
    scale = true;
    out.scalingReason = "the unscaled solve failed";
  }
  return out;
}

}  // namespace obsctl::synth
