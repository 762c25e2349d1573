// The sampled-data certificate on the D-scaled relaxation: wherever the vertices can be
// enumerated (q <= 3 here), the relaxation's exact proof and the exact vertex check of the
// same P agree, and the relaxation's margin and decrease rate are never better than the
// vertices'; a broken multiplier, P, gain or rate is refused, by both where the claim is
// false.
#include <gtest/gtest.h>

#include "../../../bench/chain_spec.hpp"
#include "../test_specs.hpp"
#include "pipeline/design_run.hpp"
#include "sampled/discrete_certificate.hpp"
#include "sampled/discrete_loop.hpp"
#include "sampled/relaxed_discrete.hpp"
#include "sampled/relaxed_discrete_search.hpp"
#include "sampled_check/sampled_check.hpp"

namespace obsctl {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Designed {
  Spec spec;
  Polytope poly;
  pipeline::DesignRun run;
  VectorXd z0;
  MatrixXd P;  // diag(Pc, P0)
};

Designed design(const std::string& text) {
  Designed d{parseSpec(text, "test.toml"), {}, {}, {}, {}};
  d.spec.design.relaxation = "d-scaling";
  d.poly = buildPolytope(d.spec);
  d.run = pipeline::designAndCertify(d.spec, d.poly, *solver::makeCsdpSolver(), {});
  const int n = d.spec.n();
  d.z0.resize(2 * n);
  d.z0 << d.spec.design.x0, d.spec.design.x0 - d.spec.design.xhat0;
  d.P = MatrixXd::Zero(2 * n, 2 * n);
  d.P.topLeftCorner(n, n) = d.run.design.Pc;
  d.P.bottomRightCorner(n, n) = d.run.design.P0;
  return d;
}

const Designed& chainOfTwo() {
  static const Designed d = design(bench::chainSpec(2));
  return d;
}

sampled::DiscreteModel model(const Designed& d, const MatrixXd& K, const MatrixXd& L, double rate) {
  return sampled::idealModel(d.poly, K, L, rate);
}

sampled::DiscreteLft lft(const Designed& d, const MatrixXd& K, const MatrixXd& L, double rate) {
  return sampled::discreteLft(model(d, K, L, rate), d.run.design.cost.Mplus, d.z0);
}

sampled::RelaxedDiscreteSearch multiplier(const sampled::DiscreteLft& loop, const MatrixXd& P) {
  solver::SdpOptions quick;
  quick.checkInfeasibility = false;
  return sampled::findDiscreteMultiplier(loop, P, *solver::makeCsdpSolver(), quick);
}

// P and D together (the continuous certificate's P need not carry the sampled claim).
sampled::RelaxedDiscreteSearch joint(const sampled::DiscreteLft& loop) {
  solver::SdpOptions quick;
  quick.checkInfeasibility = false;
  return sampled::findDiscreteLyapunovRelaxed(loop, *solver::makeCsdpSolver(), quick);
}

std::string firstFailure(const verify::Certificate& c) { return c.failures.empty() ? "" : c.failures.front(); }

// Smallest eigenvalue of -D_v over the vertices, in long double from the exact block: what
// no proven margin can exceed.
double smallestVertexMargin(const sampled::DiscreteLoop& loop, const MatrixXd& P) {
  const sampled::RationalMatrix p = sampled::RationalMatrix::fromDouble(P);
  double out = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < loop.vertices.size(); ++v) {
    const MatrixXd d = sampled::decreaseBlock(loop, p, v).toLongDouble().cast<double>();
    out = std::min(out, -Eigen::SelfAdjointEigenSolver<MatrixXd>(d, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
  }
  return out;
}

void expectBothProofsAgree(const std::string& text, std::size_t q, std::size_t r) {
  const Designed d = design(text);
  ASSERT_EQ(d.poly.fCoords.size(), q);
  ASSERT_EQ(d.poly.gCoords.size(), r);
  ASSERT_TRUE(d.run.certified());
  const synth::Synthesis& s = d.run.design;
  const double vm = d.spec.design.verifyMargin;
  for (const double rate : {1000.0, 5000.0}) {
    SCOPED_TRACE(std::to_string(rate) + " Hz");
    const sampled::DiscreteLft loop = lft(d, s.K, s.L, rate);
    EXPECT_EQ(loop.terms(), 2 * q + r);
    const sampled::RelaxedDiscreteSearch found = joint(loop);
    ASSERT_TRUE(found.solved());
    const sampled::DiscreteCertificate relaxed = sampled::certifyDiscreteRelaxed(loop, found.P, found.D, vm);
    ASSERT_TRUE(relaxed.certified()) << firstFailure(relaxed.check);
    EXPECT_TRUE(sampled::provenDiscreteRelaxed(loop, found.P, found.D, vm));
    ASSERT_EQ(relaxed.check.vertices.size(), 1u);
    // The same P at every vertex, exactly: the lemma says this follows.
    const sampled::DiscreteLoop vertices = sampled::augmentedLoop(model(d, s.K, s.L, rate), s.cost.Mplus, d.z0);
    EXPECT_EQ(vertices.vertices.size(), std::size_t{1} << (2 * q + r));
    const sampled::DiscreteCertificate atVertices = sampled::certifyDiscrete(vertices, found.P, vm);
    EXPECT_TRUE(atVertices.certified()) << firstFailure(atVertices.check);
    // The relaxation's margin bounds every vertex's from below, and its decrease from above.
    const double m = relaxed.check.vertices.front().margin;
    EXPECT_GT(m, 0.0);
    EXPECT_LE(m, smallestVertexMargin(vertices, found.P) * (1 + 1e-9));
    EXPECT_LT(relaxed.rhoMax, 1.0);
    EXPECT_GE(relaxed.rhoMax, atVertices.rhoMax * (1 - 1e-12));
    // Its size bound is above every vertex's ||D_v||_F.
    for (const verify::VertexReport& v : atVertices.check.vertices) EXPECT_LE(v.size, relaxed.check.vertices.front().size * (1 + 1e-9));
  }
}

TEST(RelaxedDiscrete, RobotBothProofsAgree) { expectBothProofsAgree(test::robotSpecText(), 1, 1); }
TEST(RelaxedDiscrete, ChainOfTwoBothProofsAgree) { expectBothProofsAgree(bench::chainSpec(2), 2, 0); }
// Three varying entries in one row of df/dx and one in dg/dx: 4^3 2 = 128 vertices.
TEST(RelaxedDiscrete, SeveralEntriesInOneRowBothProofsAgree) {
  expectBothProofsAgree(test::robotWith("f = [\"0\", \"0\", \"0\", \"gamma*sin(x3)\"]",
                                        "f = [\"0\", \"0\", \"0\", \"gamma*sin(x3) + 0.5*sin(x1) + 0.4*sin(x4)\"]"),
                        3, 1);
}

TEST(RelaxedDiscrete, BrokenMultiplierIsRefused) {
  const Designed& d = chainOfTwo();
  const synth::Synthesis& s = d.run.design;
  const double vm = d.spec.design.verifyMargin;
  const sampled::DiscreteLft loop = lft(d, s.K, s.L, 1000.0);
  const sampled::RelaxedDiscreteSearch found = joint(loop);
  ASSERT_TRUE(found.solved());
  ASSERT_TRUE(sampled::certifyDiscreteRelaxed(loop, found.P, found.D, vm).certified());
  VectorXd negative = found.D;
  negative(0) = -negative(0);
  VectorXd tiny = found.D;
  tiny(1) *= 1e-9;  // U D^-1 U^T explodes
  VectorXd huge = found.D;
  huge(2) *= 1e9;  // V^T D V explodes
  for (const VectorXd& D : {negative, tiny, huge, VectorXd(found.D.head(found.D.size() - 1))}) {
    const sampled::DiscreteCertificate c = sampled::certifyDiscreteRelaxed(loop, found.P, D, vm);
    EXPECT_FALSE(c.certified());
    EXPECT_FALSE(c.check.failures.empty());
    EXPECT_FALSE(sampled::provenDiscreteRelaxed(loop, found.P, D, vm));
  }
}

// A P or gain for which some vertex fails (the exact vertex check says so) is refused by
// the relaxation whatever multiplier the solver finds for it.
TEST(RelaxedDiscrete, BrokenPOrGainIsRefusedWhereTheVerticesFail) {
  const Designed& d = chainOfTwo();
  const synth::Synthesis& s = d.run.design;
  const double vm = d.spec.design.verifyMargin;
  const int n = d.spec.n();
  MatrixXd smallP0 = d.P;
  smallP0.bottomRightCorner(n, n) *= 1e-6;  // the observer's decrease no longer pays for K's cost term
  MatrixXd indefinite = d.P;
  indefinite(0, 0) = -indefinite(0, 0);
  struct Case {
    std::string what;
    MatrixXd K, L, P;
    double rate;
  };
  const std::vector<Case> cases{{"P0 times 1e-6", s.K, s.L, smallP0, 1000.0},
                                {"P indefinite", s.K, s.L, indefinite, 1000.0},
                                {"L negated", s.K, -s.L, d.P, 1000.0},
                                {"K negated", -s.K, s.L, d.P, 1000.0},
                                {"L times 40 at 1 kHz", s.K, 40.0 * s.L, d.P, 1000.0},
                                {"5 Hz", s.K, s.L, d.P, 5.0}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const sampled::DiscreteLft loop = lft(d, c.K, c.L, c.rate);
    const sampled::DiscreteLoop vertices = sampled::augmentedLoop(model(d, c.K, c.L, c.rate), s.cost.Mplus, d.z0);
    EXPECT_FALSE(sampled::certifyDiscrete(vertices, c.P, vm).certified());
    const sampled::RelaxedDiscreteSearch found = multiplier(loop, c.P);
    const VectorXd D = found.solved() ? found.D : VectorXd::Ones(static_cast<Eigen::Index>(loop.terms()));
    EXPECT_FALSE(sampled::certifyDiscreteRelaxed(loop, c.P, D, vm).certified());
    EXPECT_FALSE(sampled::provenDiscreteRelaxed(loop, c.P, D, vm));
  }
}

// The rates one (P, D) certifies: proven at the lowest end; a fifth lower is refused.
TEST(RelaxedDiscrete, RateRangeIsProvenAtItsLowestEnd) {
  const Designed& d = chainOfTwo();
  const synth::Synthesis& s = d.run.design;
  const double vm = d.spec.design.verifyMargin;
  const auto at = [&](double rate) { return lft(d, s.K, s.L, rate); };
  const sampled::RelaxedDiscreteSearch found = joint(at(1000.0));
  ASSERT_TRUE(found.solved());
  const sampled::RateRange range = sampled::rangeOfRelaxedCertificate(at, found.P, found.D, 1000.0, vm);
  ASSERT_TRUE(range.found);
  EXPECT_FALSE(range.searched);
  EXPECT_LT(range.lowestHz, 1000.0);
  EXPECT_TRUE(sampled::provenDiscreteRelaxed(at(range.lowestHz), found.P, found.D, vm));
  EXPECT_FALSE(sampled::provenDiscreteRelaxed(at(std::floor(0.8 * range.lowestHz)), found.P, found.D, vm));
  // Proven at one rate, proven at a faster one with the same P and D.
  EXPECT_TRUE(sampled::provenDiscreteRelaxed(at(3.0 * range.lowestHz), found.P, found.D, vm));
}

// What synth and verify run: a d-scaling design's sampled verdict comes from the relaxation,
// for the solve's gains and the header's constants.
TEST(RelaxedDiscrete, SampledCheckOfADScalingDesignUsesTheRelaxation) {
  const Designed& d = chainOfTwo();
  const synth::Synthesis& s = d.run.design;
  const sampled::SampledVerdict v = sampled::checkSampled(d.spec, d.poly, s.K, s.L, s.cost.Mplus, *solver::makeCsdpSolver(), {},
                                                          false, false, &d.P);
  EXPECT_TRUE(v.covered);
  EXPECT_EQ(v.relaxation, "d-scaling");
  EXPECT_TRUE(v.certifiedAtRate()) << firstFailure(v.solve.cert.check);
  EXPECT_TRUE(v.header.certified);
  EXPECT_EQ(v.solve.multiplier.size(), 4);
  // Without the continuous P, P is solved for with the multiplier.
  const sampled::SampledVerdict fresh =
      sampled::checkSampled(d.spec, d.poly, s.K, s.L, s.cost.Mplus, *solver::makeCsdpSolver(), {}, false, false);
  EXPECT_TRUE(fresh.certifiedAtRate()) << firstFailure(fresh.solve.cert.check);
  const sampled::SampledVerdict broken =
      sampled::checkSampled(d.spec, d.poly, s.K, -s.L, s.cost.Mplus, *solver::makeCsdpSolver(), {}, false, false, &d.P);
  EXPECT_FALSE(broken.certifiedAtRate());
}

}  // namespace
}  // namespace obsctl
