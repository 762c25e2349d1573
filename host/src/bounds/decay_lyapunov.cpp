#include "bounds/decay_lyapunov.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Eigenvalues>

#include "lmi/lmi_builder.hpp"

namespace obsctl::bounds {
namespace {

using Q = verify::RationalMatrix;

Eigen::MatrixXd toDouble(const Q& m) { return m.toLongDouble().cast<double>(); }

// One SDP: P >= I, -He(P Phi_v) - h Phi_v^T P Phi_v - lambda P >= eps I, least trace (a
// well-conditioned P keeps the ultimate bound tight). Empty when no P was found.
std::optional<Eigen::MatrixXd> solveFor(const std::vector<Eigen::MatrixXd>& phis, double h, double lambda,
                                        const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  const int n2 = static_cast<int>(phis.front().rows());
  lmi::Variables vars;
  const lmi::SymmetricVar p = vars.symmetric(n2);
  lmi::LmiBuilder b(vars);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n2, n2);
  b.requirePositiveDefinite([=](const Eigen::VectorXd& y) { return Eigen::MatrixXd(lmi::Variables::value(y, p) - I); }, 0.0);
  for (const Eigen::MatrixXd& phi : phis)
    b.requirePositiveDefinite(
        [=](const Eigen::VectorXd& y) {
          const Eigen::MatrixXd P = lmi::Variables::value(y, p);
          const Eigen::MatrixXd pphi = P * phi;
          return Eigen::MatrixXd(-(pphi + pphi.transpose()) - h * phi.transpose() * P * phi - lambda * P);
        },
        1e-7);
  b.minimise([=](const Eigen::VectorXd& y) { return lmi::Variables::value(y, p).trace(); });
  // A failed try is a step of a search, never a claim: its infeasibility is not proven.
  solver::SdpOptions quick = options;
  quick.checkInfeasibility = false;
  const solver::SdpResult r = solver.solve(b.problem(), quick);
  if (r.status != solver::SdpStatus::Optimal && r.status != solver::SdpStatus::NearOptimal) return std::nullopt;
  return lmi::Variables::value(r.y, p);
}

// The loop matrices with near-copies left out: two vertices whose Phi differ by at most
// 2^-40 of the larger entry give the solver the same constraint to far below its tolerance
// (1e-8) and below the 2^-24 to which its P is rounded. That happens where a polytope
// coordinate multiplies a gain the design left at zero, e.g. an observer column that the
// solve drives to 1e-13: every such coordinate doubles the vertices and adds nothing. Only
// the solve is smaller (solveDecay screens its P at every vertex); every claim is still
// proven exactly at every vertex.
std::vector<Eigen::MatrixXd> distinctPhis(const std::vector<Eigen::MatrixXd>& phis) {
  std::vector<Eigen::MatrixXd> out;
  for (const Eigen::MatrixXd& phi : phis) {
    const double tolerance = std::ldexp(phi.cwiseAbs().maxCoeff(), -40);
    const auto near = [&](const Eigen::MatrixXd& kept) { return (kept - phi).cwiseAbs().maxCoeff() <= tolerance; };
    if (std::none_of(out.begin(), out.end(), near)) out.push_back(phi);
  }
  return out;
}

// The Phi at which P misses solveFor's constraints, in double (a Cholesky factorisation
// each, the margin 1e-7 halved for the rounding of this test): what a solve over part of
// the vertices is screened with. Not a proof.
std::vector<Eigen::MatrixXd> violatedAt(const std::vector<Eigen::MatrixXd>& phis, const Eigen::MatrixXd& P, double h,
                                        double lambda) {
  const Eigen::Index n2 = P.rows();
  std::vector<Eigen::MatrixXd> out;
  for (const Eigen::MatrixXd& phi : phis) {
    const Eigen::MatrixXd pphi = P * phi;
    const Eigen::MatrixXd block = -(pphi + pphi.transpose()) - h * phi.transpose() * pphi - lambda * P -
                                  0.5e-7 * Eigen::MatrixXd::Identity(n2, n2);
    if (Eigen::LLT<Eigen::MatrixXd>(0.5 * (block + block.transpose())).info() != Eigen::Success) out.push_back(phi);
  }
  return out;
}

}  // namespace

std::string checkDecay(const std::vector<LoopVertex>& vertices, double rateHz, const Q& P, const mpq_class& lambda) {
  const mpq_class h = rateHz > 0 ? mpq_class(1 / mpq_class(rateHz)) : mpq_class(0);
  for (int r = 0; r < P.rows(); ++r)
    for (int c = 0; c < r; ++c)
      if (P(r, c) != P(c, r)) return "P is not symmetric";
  if (!verify::isPositiveDefinite(P)) return "P is not positive definite (exact check)";
  const verify::DecayBlocks blocks(P);
  for (const LoopVertex& v : vertices)
    if (!blocks.positiveDefinite(v.phi, h, lambda)) return "the decay fails at vertex " + v.label + " (exact check)";
  return {};
}

namespace {

// The certificate of a P whose decay lambda the exact check has passed at step h.
DecayCertificate provenDecay(const Q& P, const mpq_class& lambda, const mpq_class& h) {
  DecayCertificate c;
  c.proven = true;
  c.P = P;
  c.lambda = lambda;
  c.rho = 1 - h * lambda;
  return c;
}

}  // namespace

DecayCertificate decayOf(const std::vector<LoopVertex>& vertices, double rateHz, const Q& P) {
  DecayCertificate out;
  out.failure = "no vertices";
  if (vertices.empty()) return out;
  const double h = rateHz > 0 ? 1.0 / rateHz : 0.0;
  const mpq_class hq = rateHz > 0 ? mpq_class(1 / mpq_class(rateHz)) : mpq_class(0);
  const Eigen::MatrixXd p = toDouble(P);
  double lambda = std::numeric_limits<double>::infinity();
  for (const LoopVertex& v : vertices) {
    const Eigen::MatrixXd phi = toDouble(v.phi);
    const Eigen::MatrixXd pphi = p * phi;
    const Eigen::MatrixXd a = -(pphi + pphi.transpose()) - h * phi.transpose() * pphi;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (a + a.transpose()), p, Eigen::EigenvaluesOnly);
    lambda = eig.info() == Eigen::Success ? std::min(lambda, eig.eigenvalues().minCoeff()) : 0.0;
  }
  out.failure = "the exact check refuses this P even without decay";
  for (const double factor : {1 - 0x1p-20, 1 - 0x1p-10, 0.99, 0.9, 0.5, 0.0}) {
    const mpq_class lq(std::max(0.0, lambda * factor));
    if (const std::string failure = checkDecay(vertices, rateHz, P, lq); !failure.empty()) {
      out.failure = failure;
      if (lq == 0) break;
      continue;
    }
    out = provenDecay(P, lq, hq);
    break;
  }
  return out;
}

std::optional<Q> solveDecay(const std::vector<LoopVertex>& vertices, double rateHz, double lambda,
                            const solver::SdpSolver& solver, const solver::SdpOptions& options,
                            const std::vector<bool>& first) {
  if (vertices.empty()) return std::nullopt;
  std::vector<Eigen::MatrixXd> phis, seed;
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    phis.push_back(toDouble(vertices[k].phi));
    if (k < first.size() && first[k]) seed.push_back(phis.back());
  }
  const double h = rateHz > 0 ? 1.0 / rateHz : 0.0;
  const std::vector<Eigen::MatrixXd> distinct = distinctPhis(phis);
  // The least-trace P over part of the vertices, when it meets the constraints at all of
  // them, is the least-trace P over all of them: the part's problem is a relaxation of the
  // whole one (fewer constraints, the same objective), and a relaxation's minimiser that is
  // feasible for the whole problem minimises it too. So the solve starts from `first` (or
  // the distinct vertices), adds the vertices the screen finds violated, and solves the
  // whole problem only when two rounds of that do not settle it. A part the solver finds no
  // P for ends the search: the whole problem has more constraints.
  std::vector<Eigen::MatrixXd> part = seed.empty() ? distinct : distinctPhis(seed);
  std::optional<Eigen::MatrixXd> P;
  for (int round = 0; round < 2 && part.size() < phis.size(); ++round) {
    P = solveFor(part, h, lambda, solver, options);
    if (!P) return std::nullopt;
    const std::vector<Eigen::MatrixXd> violated = violatedAt(phis, *P, h, lambda);
    if (violated.empty()) break;
    P.reset();
    if (part.size() >= distinct.size()) break;  // nothing left to add but the near-copies
    for (const Eigen::MatrixXd& phi : violated) part.push_back(phi);
    part = distinctPhis(part);
  }
  if (!P) P = solveFor(phis, h, lambda, solver, options);
  if (!P) return std::nullopt;
  // Rounded to 24 bits below its largest entry (P >= I leaves room for that): the exact
  // checks' rationals then share one short denominator, which makes them several times
  // cheaper than with the solver's 53-bit entries.
  const double quantum = std::ldexp(1.0, std::ilogb(P->cwiseAbs().maxCoeff()) - 24);
  const Eigen::MatrixXd rounded = (0.5 * (*P + P->transpose()) / quantum).array().round() * quantum;
  return Q::fromDouble(rounded);
}

bool solvedDecay(const std::vector<LoopVertex>& vertices, double rateHz, const solver::SdpSolver& solver,
                 const solver::SdpOptions& options) {
  std::vector<Eigen::MatrixXd> phis;
  for (const LoopVertex& v : vertices) phis.push_back(toDouble(v.phi));
  return !vertices.empty() && solveFor(phis, rateHz > 0 ? 1.0 / rateHz : 0.0, 0.0, solver, options).has_value();
}

DecayCertificate fastestDecay(const std::vector<LoopVertex>& vertices, double rateHz, const solver::SdpSolver& solver,
                              const solver::SdpOptions& options, bool fastest) {
  DecayCertificate best;
  best.failure = "no common Lyapunov matrix found by the solver";
  if (vertices.empty()) return best;
  const double h = rateHz > 0 ? 1.0 / rateHz : 0.0;
  const mpq_class hq = rateHz > 0 ? mpq_class(1 / mpq_class(rateHz)) : mpq_class(0);
  std::vector<Eigen::MatrixXd> phis;
  for (const LoopVertex& v : vertices) phis.push_back(toDouble(v.phi));
  // The search trusts the solver; only its answers are proven exactly afterwards (an
  // exact check costs far more than a solve), the fastest first.
  std::vector<std::pair<double, Eigen::MatrixXd>> found;
  auto attempt = [&](double lambda) {
    auto P = solveFor(phis, h, lambda, solver, options);
    if (P) found.emplace_back(lambda, std::move(*P));
    return P.has_value();
  };
  // lambda = (1 - rho) / h lies in [0, 1 / h); the search brackets it from 1 upward.
  double lo = 0.0, hi = 1.0;
  if (attempt(lo) && fastest) {
    const double ceiling = h > 0 ? 0.5 / h : 1e6;
    while (hi < ceiling && attempt(hi)) {
      lo = hi;
      hi *= 4.0;
    }
    for (int i = 0; i < 8; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (attempt(mid))
        lo = mid;
      else
        hi = mid;
    }
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [lambda, P] : found) {
    const Q Pq = Q::fromDouble(P);
    const mpq_class lq(lambda);
    const std::string failure = checkDecay(vertices, rateHz, Pq, lq);
    if (!failure.empty()) {
      best.failure = "the solver's P is refused by the exact check: " + failure;
      continue;
    }
    best = provenDecay(Pq, lq, hq);
    break;
  }
  return best;
}

}  // namespace obsctl::bounds
