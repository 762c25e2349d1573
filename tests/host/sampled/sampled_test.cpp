// The sampled-data certificate: proven where it holds, refused where the loop or the
// candidate is wrong (a perturbed P, a gain the rate cannot carry, a rate too slow).
#include <gtest/gtest.h>

#include "../test_specs.hpp"
#include "sampled/discrete_certificate.hpp"
#include "sampled/discrete_design.hpp"
#include "sampled/discrete_lyapunov.hpp"
#include "sampled/rate_range.hpp"
#include "synth/synthesis.hpp"

namespace obsctl {
namespace {

using sampled::DiscreteLoop;
using sampled::RationalMatrix;

struct Robot {
  Spec spec;
  Polytope poly;
  synth::Synthesis design;
  Eigen::VectorXd z0;
};

const Robot& robot() {
  static const Robot r = [] {
    Robot out;
    out.spec = parseSpec(test::robotSpecText(), "robot.toml");
    out.poly = buildPolytope(out.spec);
    out.design = synth::synthesize(out.spec, out.poly, *solver::makeCsdpSolver(), {});
    out.z0.resize(2 * out.spec.n());
    out.z0 << out.spec.design.x0, out.spec.design.x0 - out.spec.design.xhat0;
    return out;
  }();
  return r;
}

DiscreteLoop robotLoop(const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, double rate) {
  const Robot& r = robot();
  return sampled::augmentedLoop(sampled::idealModel(r.poly, K, L, rate), r.design.cost.Mplus, r.z0);
}

// checkInfeasibility: prove a claim of infeasibility exactly (seconds per claim), or not.
sampled::DiscreteLyapunovSearch search(const DiscreteLoop& loop, bool checkInfeasibility = false) {
  solver::SdpOptions options;
  options.checkInfeasibility = checkInfeasibility;
  return sampled::findDiscreteLyapunov(loop, sampled::LyapunovShape::BlockDiagonal, {}, *solver::makeCsdpSolver(), options);
}

TEST(SampledLoop, EulerStepOfAScalarLoopIsExact) {
  // xdot = -x + u, y = x, K = 1, L = 2 at 10 Hz: x+ = (1 - 0.1 - 0.1) x + 0.1 e,
  // e+ = (1 - 0.1 - 0.2) e, exactly (0.1 is not a double; h = 1/10 is a rational).
  Polytope poly;
  poly.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  poly.B = Eigen::MatrixXd::Constant(1, 1, 1.0);
  poly.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  const sampled::DiscreteModel m =
      sampled::idealModel(poly, Eigen::MatrixXd::Constant(1, 1, 1.0), Eigen::MatrixXd::Constant(1, 1, 2.0), 10.0);
  const RationalMatrix step = sampled::augmentedStep(m, 0, 0, 0);
  EXPECT_EQ(step(0, 0), mpq_class(4, 5));
  EXPECT_EQ(step(0, 1), mpq_class(1, 10));
  EXPECT_EQ(step(1, 0), 0);
  EXPECT_EQ(step(1, 1), mpq_class(7, 10));
}

TEST(SampledLoop, VertexCountIsTheAugmentedPolytopes) {
  const Robot& r = robot();
  const DiscreteLoop loop = robotLoop(r.design.K, r.design.L, 1000.0);
  const auto expected = r.poly.fVertexCount() * r.poly.fVertexCount() * r.poly.gVertexCount();
  EXPECT_EQ(static_cast<int>(loop.vertices.size()), expected);
  EXPECT_EQ(expected, 8);  // a_c and a_o: df4/dx3; b: dg2/dx2
  EXPECT_EQ(loop.dimension, 8);
}

TEST(DecreaseRate, ProvenAndTightOnAKnownCase) {
  RationalMatrix p = RationalMatrix::identity(2);
  RationalMatrix a(2, 2);
  a(0, 0) = mpq_class(1, 2);
  a(1, 1) = mpq_class(1, 4);
  const double rho = sampled::provenDecreaseRate(p, a);
  EXPECT_GE(rho, 0.25);
  EXPECT_LE(rho, 0.25 * (1.0 + 1e-9));
  // Below the truth nothing proves: the check behind it is not a formality.
  const RationalMatrix gap = mpq_class(0.2499) * p - a.transpose() * p * a;
  EXPECT_FALSE(verify::isPositiveDefinite(gap));
}

TEST(DiscreteCertificate, RobotAtOneAndFiveKilohertz) {
  const Robot& r = robot();
  ASSERT_TRUE(r.design.solved());
  for (const double rate : {1000.0, 5000.0}) {
    const DiscreteLoop loop = robotLoop(r.design.K, r.design.L, rate);
    const auto found = search(loop);
    ASSERT_TRUE(found.solved()) << rate;
    const sampled::DiscreteCertificate cert = sampled::certifyDiscrete(loop, found.P, r.spec.design.verifyMargin);
    EXPECT_TRUE(cert.certified()) << rate << ": " << (cert.check.failures.empty() ? "" : cert.check.failures[0]);
    ASSERT_EQ(cert.rho.size(), loop.vertices.size());
    EXPECT_LT(cert.rhoMax, 1.0);
    EXPECT_GT(cert.rhoMax, 0.9);  // the robot's slowest vertex mode moves little in a millisecond
    EXPECT_GT(cert.costBound, 0.0);
    // Each Schur block is what was proven: rebuilt independently here, S_v > 0.
    const RationalMatrix p = RationalMatrix::fromDouble(found.P);
    for (std::size_t v = 0; v < loop.vertices.size(); ++v)
      EXPECT_TRUE(verify::isPositiveDefinite(sampled::schurBlock(loop, p, v))) << v;
  }
}

TEST(DiscreteCertificate, PerturbedLyapunovMatrixIsRefused) {
  const Robot& r = robot();
  const DiscreteLoop loop = robotLoop(r.design.K, r.design.L, 1000.0);
  const auto found = search(loop);
  ASSERT_TRUE(found.solved());
  ASSERT_TRUE(sampled::certifyDiscrete(loop, found.P, r.spec.design.verifyMargin).certified());
  // The observer block alone scaled: V no longer decreases along the x-e coupling.
  Eigen::MatrixXd p = found.P;
  p.bottomRightCorner(4, 4) *= 1e-4;
  EXPECT_FALSE(sampled::certifyDiscrete(loop, p, r.spec.design.verifyMargin).certified());
  // Not positive definite.
  p = found.P;
  p(0, 0) = -p(0, 0);
  const sampled::DiscreteCertificate neg = sampled::certifyDiscrete(loop, p, r.spec.design.verifyMargin);
  EXPECT_FALSE(neg.certified());
  EXPECT_TRUE(neg.rho.empty());
  // Not symmetric.
  p = found.P;
  p(0, 1) += 1e-6;
  EXPECT_FALSE(sampled::certifyDiscrete(loop, p, r.spec.design.verifyMargin).certified());
}

// V(z+) < V(z) alone is no certificate: the growing step Ad = 2 I with P = -I has
// D = (Ad^T P Ad - P) / h = -3 I / h < 0, but P is not positive definite, and so neither is
// the Schur form. Both checks, the full one and the one the rate searches use, refuse it.
TEST(DiscreteCertificate, DecreasingButIndefiniteVIsRefused) {
  DiscreteLoop loop;
  loop.dimension = 2;
  loop.h = mpq_class(1, 1000);
  loop.costWeight = RationalMatrix(2, 2);
  loop.vertices.push_back({"growing", {}, mpq_class(2) * RationalMatrix::identity(2)});
  loop.z0 = Eigen::VectorXd::Ones(2);
  const Eigen::MatrixXd negative = -Eigen::MatrixXd::Identity(2, 2);
  EXPECT_FALSE(sampled::provenDiscrete(loop, negative, 1e-9));
  const sampled::DiscreteCertificate cert = sampled::certifyDiscrete(loop, negative, 1e-9);
  EXPECT_FALSE(cert.certified());
  bool schurRefused = false;
  for (const std::string& f : cert.check.failures) schurRefused = schurRefused || f.find("not positive definite (exact check)") != std::string::npos;
  EXPECT_TRUE(schurRefused);
  // The same step shrinking (Ad = I / 2) with P = I is proven by both.
  loop.vertices.front().step = mpq_class(1, 2) * RationalMatrix::identity(2);
  EXPECT_TRUE(sampled::provenDiscrete(loop, Eigen::MatrixXd::Identity(2, 2), 1e-9));
  EXPECT_TRUE(sampled::certifyDiscrete(loop, Eigen::MatrixXd::Identity(2, 2), 1e-9).certified());
}

TEST(DiscreteCertificate, PerturbedGainIsRefused) {
  const Robot& r = robot();
  const DiscreteLoop good = robotLoop(r.design.K, r.design.L, 1000.0);
  const auto found = search(good);
  ASSERT_TRUE(found.solved());
  // The same P with an observer gain the step cannot carry at 1 kHz (h ||L|| ~ 20).
  const DiscreteLoop bad = robotLoop(r.design.K, 100.0 * r.design.L, 1000.0);
  EXPECT_FALSE(sampled::certifyDiscrete(bad, found.P, r.spec.design.verifyMargin).certified());
  // Nor does the search find another.
  const auto none = search(bad);
  EXPECT_FALSE(none.solved());
}

TEST(DiscreteCertificate, TooSlowARateIsRefused) {
  // The shipped gains at 50 Hz: a vertex's step has spectral radius above 1, so no P exists.
  const Robot& r = robot();
  const DiscreteLoop loop = robotLoop(r.design.K, r.design.L, 50.0);
  const auto found = search(loop, true);
  EXPECT_FALSE(found.solved());
  // Not merely none found: CSDP's certificate of infeasibility passes the exact check.
  EXPECT_TRUE(found.provenImpossible()) << found.solve.certificateCheck;
  const auto fast = search(robotLoop(r.design.K, r.design.L, 1000.0));
  ASSERT_TRUE(fast.solved());
  EXPECT_FALSE(sampled::certifyDiscrete(loop, fast.P, r.spec.design.verifyMargin).certified());
}

TEST(RateRange, EachEndIsWhatItSays) {
  const Robot& r = robot();
  sampled::RateRangeOptions options;
  options.requiredRelativeMargin = r.spec.design.verifyMargin;
  const auto loopAt = [&](double rate) { return robotLoop(r.design.K, r.design.L, rate); };
  const auto solver = solver::makeCsdpSolver();
  const sampled::RateRange range = sampled::certifiedRateRange(loopAt, options, *solver, {});
  ASSERT_TRUE(range.found);
  EXPECT_TRUE(range.atLowest.certified());
  EXPECT_LT(range.lowestHz, 1000.0);
  EXPECT_EQ(range.refusedHz, range.lowestHz - 1.0);  // whole Hz, to the resolution
  // Checked again from scratch: certified at the lowest end, refused one Hz below it.
  EXPECT_TRUE(sampled::certifyAtRate(loopAt(range.lowestHz), options, *solver, {}).certified);
  EXPECT_FALSE(sampled::certifyAtRate(loopAt(range.refusedHz), options, *solver, {}).certified);
  // Monotone: the lowest end's P holds at a faster rate too (the claim above the end).
  EXPECT_TRUE(sampled::certifyDiscrete(loopAt(4 * range.lowestHz), range.atLowest.P, options.requiredRelativeMargin).certified());
  EXPECT_FALSE(sampled::certifyDiscrete(loopAt(range.refusedHz), range.atLowest.P, options.requiredRelativeMargin).certified());
}

// synth's range without a search: where the P found at 1 kHz stops. Proven at its end,
// and the longest-step estimate is tight (5 % lower, the same P fails); a perturbed P is
// refused at that end.
TEST(RateRange, TheRangeOfOnePIsProvenAtItsEndAndTight) {
  const Robot& r = robot();
  sampled::RateRangeOptions options;
  options.requiredRelativeMargin = r.spec.design.verifyMargin;
  const auto loopAt = [&](double rate) { return robotLoop(r.design.K, r.design.L, rate); };
  const auto found = search(loopAt(1000.0));
  ASSERT_TRUE(found.solved());
  const sampled::RateRange range = sampled::rangeOfCertificate(loopAt, found.P, 1000.0, options);
  ASSERT_TRUE(range.found);
  EXPECT_FALSE(range.searched);
  EXPECT_EQ(range.refusedHz, 0.0);
  EXPECT_LT(range.lowestHz, 1000.0);
  EXPECT_TRUE(sampled::certifyDiscrete(loopAt(range.lowestHz), found.P, options.requiredRelativeMargin).certified());
  EXPECT_TRUE(sampled::certifyDiscrete(loopAt(5000.0), found.P, options.requiredRelativeMargin).certified());
  EXPECT_FALSE(sampled::provenDiscrete(loopAt(std::floor(0.95 * range.lowestHz)), found.P, options.requiredRelativeMargin));
  Eigen::MatrixXd bad = found.P;
  bad(0, 0) *= 0.5;
  EXPECT_FALSE(sampled::certifyDiscrete(loopAt(range.lowestHz), bad, options.requiredRelativeMargin).certified());
  const sampled::RateRange badRange = sampled::rangeOfCertificate(loopAt, bad, 1000.0, options);
  EXPECT_EQ(badRange.lowestHz, 1000.0);  // nothing below the rate it was given for
}

TEST(DiscreteDesign, CertifiedWhereTheContinuousDesignIsNot) {
  // The robot at 40 Hz: the continuous design's gains are refused there (its certified
  // rates start above 40 Hz), the design for the rate is proven.
  const Robot& r = robot();
  constexpr double kRate = 40.0;
  sampled::RateRangeOptions options;
  options.requiredRelativeMargin = r.spec.design.verifyMargin;
  const auto solver = solver::makeCsdpSolver();
  EXPECT_FALSE(sampled::certifyAtRate(robotLoop(r.design.K, r.design.L, kRate), options, *solver, {}).certified);
  const synth::DesignData data = synth::makeDesignData(r.spec, r.poly, r.design.cost);
  const sampled::DiscreteDesign d = sampled::designDiscrete(data, kRate, *solver, {});
  ASSERT_TRUE(d.solved());
  EXPECT_LE(d.K.operatorNorm(), r.spec.design.maxGainK * (1 + 1e-6));
  EXPECT_LE(d.L.operatorNorm(), r.spec.design.maxGainL * (1 + 1e-6));
  EXPECT_TRUE(sampled::certifyAtRate(robotLoop(d.K, d.L, kRate), options, *solver, {}).certified);
  // Its own P (diag(Pc, P0) of step 2) is a certificate too, and a perturbed gain is not.
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(8, 8);
  p.topLeftCorner(4, 4) = d.Pc;
  p.bottomRightCorner(4, 4) = d.P0;
  p = 0.5 * (p + p.transpose()).eval();
  EXPECT_TRUE(sampled::certifyDiscrete(robotLoop(d.K, d.L, kRate), p, 0.0).certified());
  EXPECT_FALSE(sampled::certifyDiscrete(robotLoop(3.0 * d.K, d.L, kRate), p, 0.0).certified());
}

}  // namespace
}  // namespace obsctl
