#include <gtest/gtest.h>

#include "../test_specs.hpp"
#include "pipeline/design_run.hpp"
#include "synth/synthesis.hpp"
#include "verify/certificate.hpp"

namespace obsctl {
namespace {

struct Designed {
  Spec spec;
  Polytope poly;
  synth::Synthesis design;
};

Designed designRobot(const std::string& text) {
  Spec spec = parseSpec(text, "t.toml");
  Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  synth::Synthesis design = synth::synthesize(spec, poly, *solver, solver::SdpOptions{});
  return {std::move(spec), std::move(poly), std::move(design)};
}

TEST(CostWeight, PaperWeightIsIndefiniteAndReplacedByItsPsdPart) {
  const Spec spec = parseSpec(test::robotSpecText(), "t.toml");
  const synth::CostWeight w = synth::makeCostWeight(spec.design);
  EXPECT_TRUE(w.indefinite);
  EXPECT_NEAR(w.minEigenvalue, -0.1946, 5e-4);  // docs/method.md, Cost weight
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> plus(w.Mplus);
  EXPECT_GT(plus.eigenvalues().minCoeff(), 0.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gap(w.Mplus - w.M);
  EXPECT_GT(gap.eigenvalues().minCoeff(), 0.0);
  const Eigen::MatrixXd f = w.factor();
  EXPECT_LT((f.transpose() * f - w.Mplus).norm(), 1e-12);
}

TEST(Synthesis, RobotIsCertifiedWithinTheGainBounds) {
  const Designed d = designRobot(test::robotSpecText());
  ASSERT_TRUE(d.design.solved()) << d.design.step1.solve.message << " / " << d.design.step2.solve.message;
  EXPECT_LE(d.design.K.operatorNorm(), 100.0 * (1 + 1e-6));
  EXPECT_LE(d.design.L.operatorNorm(), 200.0 * (1 + 1e-6));
  EXPECT_GT(d.design.costBound, 0.0);
  const synth::CostWeight& w = d.design.cost;
  const verify::Certificate cert = verify::certifyAugmented(d.poly, {w.M, w.Mplus, 0.0}, d.design.K, d.design.L,
                                                            d.design.Pc, d.design.P0, d.spec.design.verifyMargin);
  EXPECT_TRUE(cert.certified) << (cert.failures.empty() ? "" : cert.failures[0]);
  EXPECT_EQ(cert.vertices.size(), 8U) << "independent (a_c, a_o, b): 2 * 2 * 2";
  const verify::Certificate state = verify::certifyController(d.poly, {w.M, w.Mplus, 0.0}, d.design.K,
                                                              d.design.PcStateFeedback, d.spec.design.verifyMargin);
  EXPECT_TRUE(state.certified);
  // Closed-loop vertices are Hurwitz: a necessary condition the certificate implies.
  for (const auto& m : verify::controllerModes(d.poly, d.design.K)) EXPECT_LT(m.spectralAbscissa, 0.0);
  for (const auto& m : verify::observerModes(d.poly, d.design.L)) EXPECT_LT(m.spectralAbscissa, 0.0);
}

TEST(Synthesis, DecayRateIsHonoured) {
  const Designed d = designRobot(test::robotWith("L_max = 200.0", "L_max = 200.0\ndecay_rate = 0.5"));
  ASSERT_TRUE(d.design.solved());
  for (const auto& m : verify::controllerModes(d.poly, d.design.K)) EXPECT_LT(m.spectralAbscissa, -0.5);
  for (const auto& m : verify::observerModes(d.poly, d.design.L)) EXPECT_LT(m.spectralAbscissa, -0.5);
}

TEST(Synthesis, UncontrollableUnstablePlantIsInfeasible) {
  // x1 is unstable and the input does not reach it: no K exists.
  const Designed d = designRobot(test::robotWith("[-10.0, 1.0, 0.0, 0.0]", "[1.0, 0.0, 0.0, 0.0]"));
  EXPECT_FALSE(d.design.step1.ok());
  EXPECT_EQ(d.design.step1.solve.status, solver::SdpStatus::Infeasible) << d.design.step1.solve.message;
}

TEST(Synthesis, ForcedScalingGivesACertifiedDesignInOriginalCoordinates) {
  const Designed d = designRobot(test::robotWith("L_max = 200.0", "L_max = 200.0\nscaling = \"on\""));
  ASSERT_TRUE(d.design.solved());
  EXPECT_TRUE(d.design.scaled);
  const synth::CostWeight& w = d.design.cost;
  const verify::Certificate cert = verify::certifyAugmented(d.poly, {w.M, w.Mplus, 0.0}, d.design.K, d.design.L,
                                                            d.design.Pc, d.design.P0, d.spec.design.verifyMargin);
  EXPECT_TRUE(cert.certified) << (cert.failures.empty() ? "" : cert.failures[0]);
}

// Table I at large gamma: the cost-optimal solve sits on the boundary and its certificate,
// mapped back from the scaled coordinates, misses verify_margin; designAndCertify
// re-centres the Lyapunov matrices (and if needed solves again with a margin in the
// original coordinates) until the exact check passes. About 1 s.
TEST(Pipeline, TableOneAtLargeGammaIsCertifiedInOriginalCoordinates) {
  const Spec spec = loadSpec(OBSCTL_SOURCE_DIR "/specs/table1.toml", {{"gamma", 3330.0}});
  const Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  const pipeline::DesignRun run = pipeline::designAndCertify(spec, poly, *solver, solver::SdpOptions{});
  ASSERT_TRUE(run.design.solved());
  EXPECT_TRUE(run.design.scaled);
  EXPECT_TRUE(run.certified()) << (run.augmented.failures.empty() ? "" : run.augmented.failures[0]);
  EXPECT_TRUE(run.controller.certified) << (run.controller.failures.empty() ? "" : run.controller.failures[0]);
  EXPECT_EQ(run.strictnessUsed, spec.design.strictness) << "eps is never raised";
  EXPECT_LE(run.design.K.operatorNorm(), spec.design.maxGainK);
  EXPECT_LE(run.design.L.operatorNorm(), spec.design.maxGainL);
  // The claim, checked again here from the original data alone.
  const synth::CostWeight& w = run.design.cost;
  const verify::Certificate cert = verify::certifyAugmented(poly, {w.M, w.Mplus, 0.0}, run.design.K, run.design.L,
                                                            run.design.Pc, run.design.P0, spec.design.verifyMargin);
  EXPECT_TRUE(cert.certified);
  EXPECT_GE(cert.minRelativeMargin, spec.design.verifyMargin);
}

// A certificate short of verify_margin costs one more solve of that step, not a loop: the
// second solve maximises the margin with V(0) capped at twice the first solve's. At
// gamma = 333 both steps fall short of it after the cost-optimal solve.
TEST(Pipeline, ShortMarginCostsOneMoreSolvePerStepWithinTwiceTheCost) {
  const Spec spec = loadSpec(OBSCTL_SOURCE_DIR "/specs/table1.toml", {{"gamma", 333.0}});
  const Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  const synth::Synthesis first = synth::synthesize(spec, poly, *solver, solver::SdpOptions{});
  ASSERT_TRUE(first.solved());
  const pipeline::DesignRun run = pipeline::designAndCertify(spec, poly, *solver, solver::SdpOptions{});
  EXPECT_EQ(run.solves, 4);
  EXPECT_TRUE(run.certified()) << (run.augmented.failures.empty() ? "" : run.augmented.failures[0]);
  EXPECT_TRUE(run.controller.certified);
  EXPECT_EQ(run.design.K, first.K);
  EXPECT_LE(run.design.costBound, 2.0 * first.costBound * (1.0 + 1e-9));
  EXPECT_LE(run.design.L.operatorNorm(), spec.design.maxGainL);
  // The ratio margin / size maximised in one solve, not the margin at a fixed size:
  // 1.1e-6 when it was the latter.
  EXPECT_GT(run.augmented.minRelativeMargin, 5e-6);
}

// Re-centring changes only the Lyapunov matrices, and for the same gains it moves the
// certificate away from the boundary the cost-optimal solve sits on.
TEST(Synthesis, CentringKeepsTheGainsAndWidensTheMargin) {
  const Spec spec = loadSpec(OBSCTL_SOURCE_DIR "/specs/table1.toml", {{"gamma", 333.0}});
  const Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  synth::Synthesis d = synth::synthesize(spec, poly, *solver, solver::SdpOptions{});
  ASSERT_TRUE(d.solved());
  const synth::CostWeight& w = d.cost;
  const verify::CostTerms cost{w.M, w.Mplus, 0.0};
  const double before = verify::certifyAugmented(poly, cost, d.K, d.L, d.Pc, d.P0, 0.0).minRelativeMargin;
  const Eigen::MatrixXd K = d.K, L = d.L;
  std::string note;
  ASSERT_TRUE(synth::centreLyapunov(d, spec, true, true, 1.0, *solver, solver::SdpOptions{}, note)) << note;
  EXPECT_EQ(d.K, K);
  EXPECT_EQ(d.L, L);
  const verify::Certificate after = verify::certifyAugmented(poly, cost, d.K, d.L, d.Pc, d.P0, spec.design.verifyMargin);
  EXPECT_TRUE(after.certified) << (after.failures.empty() ? "" : after.failures[0]);
  EXPECT_GT(after.minRelativeMargin, 100.0 * before);
  EXPECT_TRUE(verify::certifyController(poly, cost, d.K, d.PcStateFeedback, spec.design.verifyMargin).certified);
  EXPECT_NEAR(d.costBound, spec.design.x0.dot(d.Pc * spec.design.x0) + (spec.design.x0 - spec.design.xhat0).dot(d.P0 * (spec.design.x0 - spec.design.xhat0)),
              1e-9 * d.costBound);
}

// The margin ceiling bounds every certificate for the design's gains, the proven one
// included, so it can never sit below what the exact check proved; at gamma = 333300 (Table
// I's thin cells) it sits below verify_margin for both steps: those gains cannot be
// certified at that margin by any Lyapunov matrix, whatever the arithmetic. At 333 it
// leaves room above the proven margin.
TEST(Synthesis, MarginCeilingBoundsTheProvenMarginAndExplainsTheThinCells) {
  const auto solver = solver::makeCsdpSolver();
  for (const double gamma : {333.0, 333300.0}) {
    const Spec spec = loadSpec(OBSCTL_SOURCE_DIR "/specs/table1.toml", {{"gamma", gamma}});
    const Polytope poly = buildPolytope(spec);
    const pipeline::DesignRun run = pipeline::designAndCertify(spec, poly, *solver, solver::SdpOptions{});
    ASSERT_TRUE(run.design.solved()) << gamma;
    const double controller = synth::marginCeiling(run.design, spec, true, *solver, solver::SdpOptions{});
    const double augmented = synth::marginCeiling(run.design, spec, false, *solver, solver::SdpOptions{});
    EXPECT_GE(controller, run.controller.minRelativeMargin) << gamma;
    EXPECT_GE(augmented, run.augmented.minRelativeMargin) << gamma;
    if (gamma > 1e5) {
      EXPECT_LT(controller, spec.design.verifyMargin);
      EXPECT_LT(augmented, spec.design.verifyMargin);
    } else {
      EXPECT_GT(augmented, 2.0 * run.augmented.minRelativeMargin);  // the cost cap limits it there
    }
  }
}

TEST(Scaling, RoundTripPreservesTheClosedLoop) {
  const Spec spec = parseSpec(test::robotWith("gamma = 3.33", "gamma = 3330"), "t.toml");
  const Polytope poly = buildPolytope(spec);
  const synth::Scaling s = synth::Scaling::balance(poly);
  EXPECT_FALSE(s.isIdentity());
  const synth::CostWeight w = synth::makeCostWeight(spec.design);
  const synth::DesignData scaled = s.apply(synth::makeDesignData(spec, poly, w));
  Eigen::MatrixXd K(1, 4);
  K << 1.0, 2.0, -3.0, 4.0;
  // eig(As - Bs Ks) = tau * eig(A - B K) at every vertex.
  for (int v = 0; v < poly.fVertexCount(); ++v) {
    const Eigen::VectorXcd a = (poly.vertexA(v) - poly.B * K).eigenvalues();
    const Eigen::VectorXcd b = (scaled.poly.vertexA(v) - scaled.poly.B * s.gainKForward(K)).eigenvalues() / s.tau;
    double worst = 0.0;
    for (Eigen::Index i = 0; i < a.size(); ++i) {
      double nearest = 1e300;
      for (Eigen::Index j = 0; j < b.size(); ++j) nearest = std::min(nearest, std::abs(a(i) - b(j)));
      worst = std::max(worst, nearest / std::max(1.0, std::abs(a(i))));
    }
    EXPECT_LT(worst, 1e-9);
  }
  EXPECT_TRUE(s.gainKBack(s.gainKForward(K)).isApprox(K));
}

}  // namespace
}  // namespace obsctl
