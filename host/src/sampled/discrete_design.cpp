#include "sampled/discrete_design.hpp"

#include <cmath>

#include "lmi/lmi_builder.hpp"
#include "synth/cost_weight.hpp"

namespace obsctl::sampled {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using lmi::Variables;

MatrixXd eye(Eigen::Index n) { return MatrixXd::Identity(n, n); }

// [[l s I, X^T], [X, l s I]] >= 0  <=>  ||X||_2 <= l s.
MatrixXd normBound(const MatrixXd& x, double ls) {
  MatrixXd out(x.rows() + x.cols(), x.rows() + x.cols());
  out << ls * eye(x.cols()), x.transpose(), x, ls * eye(x.rows());
  return out;
}

bool ok(const solver::SdpResult& r) {
  return r.status == solver::SdpStatus::Optimal || r.status == solver::SdpStatus::NearOptimal;
}

}  // namespace

DiscreteDesign designDiscrete(const synth::DesignData& data, double rateHz, const solver::SdpSolver& solver,
                              const solver::SdpOptions& options) {
  const Polytope& poly = data.poly;
  const Eigen::Index n = poly.A.rows(), m = poly.B.cols(), p = poly.C.rows();
  const double h = 1.0 / rateHz;
  // The blocks' Schur complements are O(h): the strictness scales with the step.
  const double eps = data.eps * h;
  DiscreteDesign out;

  {
    synth::CostWeight weight;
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
      lmi.requirePositiveDefinite(
          [&, Av](const VectorXd& y) {
            const MatrixXd w = Variables::value(y, W);
            const MatrixXd yk = Variables::value(y, Y);
            MatrixXd zc(n + m, n);
            zc << w, -yk;
            const MatrixXd fz = std::sqrt(h) * F * zc;
            const MatrixXd aw = w + h * (Av * w - poly.B * yk);
            MatrixXd blk = MatrixXd::Zero(2 * n + r, 2 * n + r);
            blk.topLeftCorner(n, n) = w;
            blk.block(n, 0, n, n) = aw;
            blk.block(0, n, n, n) = aw.transpose();
            blk.block(n, n, n, n) = w;
            blk.block(2 * n, 0, r, n) = fz;
            blk.block(0, 2 * n, n, r) = fz.transpose();
            blk.block(2 * n, 2 * n, r, r) = eye(r);
            return blk;
          },
          eps);
    }
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, W) - Variables::value(y, s) * eye(n)); }, 0.0);
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return normBound(Variables::value(y, Y), data.maxGainK * Variables::value(y, s)); }, 0.0);
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, data.eps);
    lmi.requirePositiveDefinite(
        [&](const VectorXd& y) {
          MatrixXd blk(n + 1, n + 1);
          blk << Variables::value(y, t), data.x0.transpose(), data.x0, Variables::value(y, W);
          return blk;
        },
        0.0);
    lmi.minimise([&](const VectorXd& y) { return Variables::value(y, t); });
    out.step1 = solver.solve(lmi.problem(), options);
    if (!ok(out.step1)) return out;
    out.W = Variables::value(out.step1.y, W);
    out.K = Variables::value(out.step1.y, Y) * out.W.inverse();
  }

  {
    const MatrixXd& K = out.K;
    MatrixXd T = MatrixXd::Zero(n + m, 2 * n);  // [x; u] = T [x; e]
    T.topLeftCorner(n, n) = eye(n);
    T.bottomLeftCorner(m, n) = -K;
    T.bottomRightCorner(m, n) = K;
    const MatrixXd hQt = h * T.transpose() * data.Mplus * T;
    const MatrixXd hBK = h * poly.B * K;
    Variables v;
    const auto Pc = v.symmetric(static_cast<int>(n));
    const auto P0 = v.symmetric(static_cast<int>(n));
    const auto Z = v.matrix(static_cast<int>(n), static_cast<int>(p));
    const auto s = v.scalar();
    lmi::LmiBuilder lmi(v);
    for (int ac = 0; ac < poly.fVertexCount(); ++ac)
      for (int ao = 0; ao < poly.fVertexCount(); ++ao)
        for (int b = 0; b < poly.gVertexCount(); ++b) {
          const MatrixXd xc = eye(n) + h * poly.vertexA(static_cast<unsigned>(ac)) - hBK;
          const MatrixXd xo = eye(n) + h * poly.vertexA(static_cast<unsigned>(ao));
          const MatrixXd G = poly.vertexG(static_cast<unsigned>(b));
          lmi.requirePositiveDefinite(
              [&, xc, xo, G](const VectorXd& y) {
                const MatrixXd pc = Variables::value(y, Pc);
                const MatrixXd p0 = Variables::value(y, P0);
                const MatrixXd z = Variables::value(y, Z);
                MatrixXd P = MatrixXd::Zero(2 * n, 2 * n);
                P.topLeftCorner(n, n) = pc;
                P.bottomRightCorner(n, n) = p0;
                MatrixXd pad = MatrixXd::Zero(2 * n, 2 * n);
                pad.topLeftCorner(n, n) = pc * xc;
                pad.topRightCorner(n, n) = pc * hBK;
                pad.bottomRightCorner(n, n) = p0 * xo - h * z * G;
                MatrixXd blk(4 * n, 4 * n);
                blk << P - hQt, pad.transpose(), pad, P;
                return blk;
              },
              eps);
        }
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return Variables::value(y, Pc); }, data.eps);
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd(Variables::value(y, P0) - Variables::value(y, s) * eye(n)); }, 0.0);
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return normBound(Variables::value(y, Z), data.maxGainL * Variables::value(y, s)); }, 0.0);
    lmi.requirePositiveDefinite([&](const VectorXd& y) { return MatrixXd::Constant(1, 1, Variables::value(y, s)); }, data.eps);
    lmi.minimise([&](const VectorXd& y) {
      return data.x0.dot(Variables::value(y, Pc) * data.x0) + data.e0.dot(Variables::value(y, P0) * data.e0);
    });
    out.step2 = solver.solve(lmi.problem(), options);
    if (!ok(out.step2)) return out;
    out.Pc = Variables::value(out.step2.y, Pc);
    out.P0 = Variables::value(out.step2.y, P0);
    out.L = out.P0.inverse() * Variables::value(out.step2.y, Z);
  }
  return out;
}

}  // namespace obsctl::sampled
