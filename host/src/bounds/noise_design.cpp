#include "bounds/noise_design.hpp"

#include "lmi/lmi_builder.hpp"

namespace obsctl::bounds {

std::optional<NoiseDesign> designObserverForNoise(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                                  const Eigen::MatrixXd& Mplus, double a,
                                                  const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                                  std::string& message) {
  using Eigen::MatrixXd;
  const int n = spec.n(), m = spec.m(), p = spec.p();
  lmi::Variables vars;
  const lmi::SymmetricVar vPc = vars.symmetric(n), vP0 = vars.symmetric(n);
  const lmi::MatrixVar vZ = vars.matrix(n, p);
  const lmi::ScalarVar vS = vars.scalar();
  lmi::LmiBuilder b(vars);
  const double eps = spec.design.strictness;
  const double lmax = spec.design.maxGainL;
  const double mu = spec.design.decayRate;
  MatrixXd T = MatrixXd::Zero(n + m, 2 * n);  // [x; u] = T [x; e]
  T.topLeftCorner(n, n).setIdentity();
  T.block(n, 0, m, n) = -K;
  T.block(n, n, m, n) = K;
  const MatrixXd Qt = T.transpose() * Mplus * T;
  const MatrixXd BK = poly.B * K;
  const MatrixXd In = MatrixXd::Identity(n, n);
  b.requirePositiveDefinite([=](const Eigen::VectorXd& y) { return MatrixXd(lmi::Variables::value(y, vPc)); }, eps);
  b.requirePositiveDefinite([=](const Eigen::VectorXd& y) { return MatrixXd(lmi::Variables::value(y, vP0) - y(vS.offset) * In); }, 0.0);
  b.requirePositiveDefinite([=](const Eigen::VectorXd& y) { return MatrixXd::Constant(1, 1, y(vS.offset)); }, eps);
  if (lmax > 0)
    b.requirePositiveDefinite(
        [=](const Eigen::VectorXd& y) {
          const MatrixXd Z = lmi::Variables::value(y, vZ);
          MatrixXd g = MatrixXd::Zero(n + p, n + p);
          g.topLeftCorner(p, p) = lmax * y(vS.offset) * MatrixXd::Identity(p, p);
          g.bottomRightCorner(n, n) = lmax * y(vS.offset) * In;
          g.block(0, p, p, n) = Z.transpose();
          g.block(p, 0, n, p) = Z;
          return g;
        },
        0.0);
  const std::vector<double> sigmas{-a, a};
  for (int ac = 0; ac < poly.fVertexCount(); ++ac) {
    const MatrixXd Ac = poly.vertexA(static_cast<unsigned>(ac));
    const MatrixXd Jf = Ac - spec.A;
    for (int ao = 0; ao < poly.fVertexCount(); ++ao)
      for (int bm = 0; bm < poly.gVertexCount(); ++bm)
        for (int b2 = 0; b2 < poly.gVertexCount(); ++b2)
          for (const double sigma : sigmas)
            for (const bool onF : {false, true}) {
              const double sf = onF ? sigma : 0.0;
              const MatrixXd Ao = poly.vertexA(static_cast<unsigned>(ao));
              const MatrixXd G = poly.vertexG(static_cast<unsigned>(bm)), G2 = poly.vertexG(static_cast<unsigned>(b2));
              b.requireNegativeDefinite(
                  [=](const Eigen::VectorXd& y) {
                    const MatrixXd Pc = lmi::Variables::value(y, vPc), P0 = lmi::Variables::value(y, vP0);
                    const MatrixXd Z = lmi::Variables::value(y, vZ);
                    MatrixXd pphi(2 * n, 2 * n);
                    pphi.topLeftCorner(n, n) = Pc * (spec.A + (1 + sf) * Jf - BK);
                    pphi.topRightCorner(n, n) = Pc * BK;
                    pphi.bottomLeftCorner(n, n) = sf * P0 * Jf - sigma * Z * G2;
                    pphi.bottomRightCorner(n, n) = P0 * Ao - Z * G;
                    MatrixXd decay = MatrixXd::Zero(2 * n, 2 * n);  // 2 mu P, as the certificate asks
                    decay.topLeftCorner(n, n) = 2 * mu * Pc;
                    decay.bottomRightCorner(n, n) = 2 * mu * P0;
                    return MatrixXd(pphi + pphi.transpose() + Qt + decay);
                  },
                  eps);
            }
  }
  const Eigen::VectorXd x0 = spec.design.x0, e0 = spec.design.x0 - spec.design.xhat0;
  b.minimise([=](const Eigen::VectorXd& y) {
    return x0.dot(lmi::Variables::value(y, vPc) * x0) + e0.dot(lmi::Variables::value(y, vP0) * e0);
  });
  const solver::SdpResult r = solver.solve(b.problem(), options);
  message = r.message;
  if (r.status != solver::SdpStatus::Optimal && r.status != solver::SdpStatus::NearOptimal) return std::nullopt;
  NoiseDesign d;
  d.Pc = lmi::Variables::value(r.y, vPc);
  d.P0 = lmi::Variables::value(r.y, vP0);
  d.L = d.P0.ldlt().solve(lmi::Variables::value(r.y, vZ));
  d.costBound = x0.dot(d.Pc * x0) + e0.dot(d.P0 * e0);
  return d;
}

}  // namespace obsctl::bounds
