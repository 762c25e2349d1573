#include "sampled/discrete_lyapunov.hpp"

#include <stdexcept>

#include "lmi/lmi_builder.hpp"

namespace obsctl::sampled {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

// Phi = (Ad - I) / h exactly, then in double: (Ad^T P Ad - P) / h computed from Ad in
// double would cancel away the digits a fast loop needs.
MatrixXd rateMatrix(const RationalMatrix& step, const mpq_class& h) {
  const RationalMatrix phi = (1 / h) * (step - RationalMatrix::identity(step.rows()));
  return phi.toLongDouble().cast<double>();
}

}  // namespace

DiscreteLyapunovSearch findDiscreteLyapunov(const DiscreteLoop& loop, LyapunovShape shape, const VectorXd& scale,
                                            const solver::SdpSolver& solver, const solver::SdpOptions& options,
                                            double tau) {
  const int N = loop.dimension;
  if (shape == LyapunovShape::BlockDiagonal && N % 2 != 0) throw std::invalid_argument("findDiscreteLyapunov: odd dimension");
  if (scale.size() != 0 && scale.size() != N / 2 && scale.size() != N)
    throw std::invalid_argument("findDiscreteLyapunov: scale has the wrong size");
  // D = diag(d, d) for z = (x, e) when d has N / 2 entries.
  VectorXd d = VectorXd::Ones(N);
  if (scale.size() == N / 2) d << scale, scale;
  if (scale.size() == N) d = scale;
  const MatrixXd D = d.asDiagonal();
  const MatrixXd Dinv = d.cwiseInverse().asDiagonal();
  const double h = loop.h.get_d() / tau;
  const MatrixXd Ws = D * (loop.costWeight.toLongDouble().cast<double>() / h) * D;  // tau W / h, scaled
  std::vector<MatrixXd> phis;
  for (const DiscreteVertex& v : loop.vertices) phis.push_back(tau * (Dinv * rateMatrix(v.step, loop.h) * D));

  Variables vars;
  const int half = N / 2;
  const auto Pc = vars.symmetric(shape == LyapunovShape::BlockDiagonal ? half : N);
  const auto P0 = shape == LyapunovShape::BlockDiagonal ? vars.symmetric(half) : lmi::SymmetricVar{};
  const auto value = [=](const VectorXd& y) {
    if (shape == LyapunovShape::Full) return Variables::value(y, Pc);
    MatrixXd p = MatrixXd::Zero(N, N);
    p.topLeftCorner(half, half) = Variables::value(y, Pc);
    p.bottomRightCorner(half, half) = Variables::value(y, P0);
    return p;
  };
  lmi::LmiBuilder lmi(vars);
  for (const MatrixXd& phi : phis)
    lmi.requireNegativeDefinite(
        [=](const VectorXd& y) {
          const MatrixXd p = value(y);
          const MatrixXd pphi = p * phi;
          return MatrixXd(pphi + pphi.transpose() + h * phi.transpose() * pphi + Ws);
        },
        1.0);
  lmi.requirePositiveDefinite(value, 1.0);
  const VectorXd z0s = loop.z0.size() == N ? VectorXd(Dinv * loop.z0) : VectorXd::Ones(N);
  lmi.minimise([=](const VectorXd& y) { return z0s.dot(value(y) * z0s); });

  DiscreteLyapunovSearch out;
  out.solve = solver.solve(lmi.problem(), options);
  if (out.solved()) {
    const MatrixXd ps = value(out.solve.y);
    const MatrixXd p = Dinv * ps * Dinv;
    out.P = 0.5 * (p + p.transpose());
  }
  return out;
}

}  // namespace obsctl::sampled
