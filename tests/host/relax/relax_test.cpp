// The D-scaled relaxation: its exact proof (dyadic congruence, relax/pd_proof.hpp), its
// certificate against the vertex check on the same design wherever the vertices can be
// enumerated, and refusals of broken multipliers and gains.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "../../../bench/chain_spec.hpp"
#include "../test_specs.hpp"
#include "io/gains_file.hpp"
#include "spec/input_error.hpp"
#include "pipeline/design_run.hpp"
#include "polytope/polytope.hpp"
#include "relax/dyadic.hpp"
#include "relax/pd_proof.hpp"
#include "relax/relaxed_certificate.hpp"
#include "relax/relaxed_design.hpp"
#include "relax/relaxed_lmis.hpp"
#include "synth/cost_weight.hpp"
#include "solver/sdp.hpp"
#include "verify/certificate.hpp"

namespace obsctl {
namespace {

using Eigen::MatrixXd;
using relax::DyadicMatrix;

MatrixXd randomSpd(int n, double smallest, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = g(rng);
  const Eigen::HouseholderQR<MatrixXd> qr(a);
  const MatrixXd q = qr.householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d(i) = smallest * std::pow(10.0, 6.0 * i / std::max(1, n - 1));
  MatrixXd s = q * d.asDiagonal() * q.transpose();
  return 0.5 * (s + s.transpose());
}

TEST(Dyadic, ProductsAndSumsAreExact) {
  const MatrixXd a = randomSpd(7, 1e-3, 1), b = randomSpd(7, 2.0, 2);
  const DyadicMatrix da = DyadicMatrix::fromDouble(a), db = DyadicMatrix::fromDouble(b);
  const verify::RationalMatrix qa = verify::RationalMatrix::fromDouble(a), qb = verify::RationalMatrix::fromDouble(b);
  const verify::RationalMatrix want = qa * qb - qb + mpq_class(0.375) * qa;
  const verify::RationalMatrix got = (da * db - db + 0.375 * da).toRational();
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) EXPECT_EQ(got(i, j), want(i, j));
}

TEST(PdProof, ProvesIllConditionedPositiveDefiniteMatrices) {
  for (int n : {3, 20, 60}) {
    const MatrixXd s = randomSpd(n, 1e-4, static_cast<unsigned>(n));
    const DyadicMatrix d = DyadicMatrix::fromDouble(s);
    EXPECT_TRUE(relax::provePositiveDefinite(d)) << n;
    const double lmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(s).eigenvalues()(0);
    const relax::MarginProof p = relax::provePositiveMargin(d, DyadicMatrix(), lmin, 0.0);
    EXPECT_GT(p.margin, 0.4 * lmin) << n;
    EXPECT_LE(p.margin, lmin * (1 + 1e-9)) << n;
    EXPECT_FALSE(p.exactFallback);
    // The same matrix shifted by slightly more than its smallest eigenvalue is refused.
    const relax::MarginProof above = relax::provePositiveMargin(d, DyadicMatrix(), 2 * lmin, 1.01 * lmin);
    EXPECT_LT(above.margin, 1.01 * lmin);
  }
}

TEST(PdProof, RefutesMatricesThatAreNotPositiveDefinite) {
  MatrixXd s = randomSpd(12, 1.0, 7);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(s);
  // One eigenvalue moved just below zero: -1e-12 against a largest of 1e6.
  s -= (eig.eigenvalues()(0) + 1e-12) * eig.eigenvectors().col(0) * eig.eigenvectors().col(0).transpose();
  s = 0.5 * (s + s.transpose());
  EXPECT_FALSE(relax::provePositiveDefinite(DyadicMatrix::fromDouble(s)));
  EXPECT_FALSE(relax::provePositiveDefinite(DyadicMatrix::fromDouble(-MatrixXd::Identity(3, 3))));
  // The answer agrees with the exact rational LDL^T.
  EXPECT_FALSE(verify::isPositiveDefinite(verify::RationalMatrix::fromDouble(s)));
}

struct Designed {
  Spec spec;
  Polytope poly;
  pipeline::DesignRun run;
};

Designed design(const std::string& text, const std::string& relaxation) {
  Designed d{parseSpec(text, "test.toml"), {}, {}};
  d.spec.design.relaxation = relaxation;
  d.poly = buildPolytope(d.spec);
  const auto solver = solver::makeCsdpSolver();
  d.run = pipeline::designAndCertify(d.spec, d.poly, *solver, {});
  return d;
}

verify::CostTerms costOf(const Designed& d) { return {d.run.design.cost.M, d.run.design.cost.Mplus, d.spec.design.decayRate}; }

// The relaxed design, then the vertex check of the same K, L, Pc, P0: the lemma says the
// second follows from the first, and here both are proven.
void expectBothProofsAgree(const std::string& text, std::size_t q, std::size_t r) {
  const Designed d = design(text, "d-scaling");
  ASSERT_EQ(d.poly.fCoords.size(), q);
  ASSERT_EQ(d.poly.gCoords.size(), r);
  EXPECT_EQ(d.run.relaxation, "d-scaling");
  ASSERT_TRUE(d.run.design.solved());
  EXPECT_TRUE(d.run.controller.certified) << (d.run.controller.failures.empty() ? "" : d.run.controller.failures.front());
  ASSERT_TRUE(d.run.augmented.certified) << (d.run.augmented.failures.empty() ? "" : d.run.augmented.failures.front());
  EXPECT_LE(d.run.solves, 4);
  const synth::Synthesis& s = d.run.design;
  const verify::Certificate vertices =
      verify::certifyAugmented(d.poly, costOf(d), s.K, s.L, s.Pc, s.P0, d.spec.design.verifyMargin);
  EXPECT_TRUE(vertices.certified) << (vertices.failures.empty() ? "" : vertices.failures.front());
  EXPECT_EQ(vertices.vertices.size(), std::size_t{1} << (2 * q + r));
  // The relaxation's margin is a lower bound for every vertex's.
  EXPECT_LE(d.run.augmented.minMargin, vertices.minMargin * (1 + 1e-9));
  const verify::Certificate controller =
      verify::certifyController(d.poly, costOf(d), s.K, s.PcStateFeedback, d.spec.design.verifyMargin);
  EXPECT_TRUE(controller.certified);
  EXPECT_LE(d.run.controller.minMargin, controller.minMargin * (1 + 1e-9));
}

TEST(Relaxation, RobotBothProofsAgree) { expectBothProofsAgree(test::robotSpecText(), 1, 1); }

TEST(Relaxation, ChainOfTwoBothProofsAgree) { expectBothProofsAgree(bench::chainSpec(2), 2, 0); }

// Three varying entries in one row of df/dx and one in dg/dx: 4^3 2 = 128 vertex blocks.
std::string oneRowSpec() {
  return test::robotWith("f = [\"0\", \"0\", \"0\", \"gamma*sin(x3)\"]",
                         "f = [\"0\", \"0\", \"0\", \"gamma*sin(x3) + 0.5*sin(x1) + 0.4*sin(x4)\"]");
}
TEST(Relaxation, SeveralEntriesInOneRowOfDfBothProofsAgree) { expectBothProofsAgree(oneRowSpec(), 3, 1); }

// Two varying entries of dg/dx, one in each output.
std::string twoSensorSpec() { return test::robotWith("g = [\"x1\", \"sin(2*x2)\"]", "g = [\"x1 + 0.2*sin(x3)\", \"sin(2*x2)\"]"); }
TEST(Relaxation, EntriesInDgBothProofsAgree) { expectBothProofsAgree(twoSensorSpec(), 1, 2); }

// The same plants under the vertex method certify too (the relaxation is an alternative,
// not the only way in).
TEST(Relaxation, TheSamePlantsCertifyWithVertices) {
  for (const std::string& text : {oneRowSpec(), twoSensorSpec()}) {
    const Designed d = design(text, "vertices");
    EXPECT_EQ(d.run.relaxation, "vertices");
    EXPECT_TRUE(d.run.certified());
  }
}

TEST(Relaxation, BrokenMultiplierOrGainIsRefused) {
  const Designed d = design(bench::chainSpec(2), "d-scaling");
  ASSERT_TRUE(d.run.augmented.certified);
  const synth::Synthesis& s = d.run.design;
  const double vm = d.spec.design.verifyMargin;
  const auto check = [&](const MatrixXd& K, const MatrixXd& L, const Eigen::VectorXd& D) {
    return relax::certifyAugmentedRelaxed(d.poly, costOf(d), K, L, s.Pc, s.P0, D, vm);
  };
  Eigen::VectorXd D = d.run.multiplierAugmented;
  Eigen::VectorXd negative = D;
  negative(0) = -negative(0);
  EXPECT_FALSE(check(s.K, s.L, negative).certified);
  Eigen::VectorXd tiny = D;
  tiny(1) *= 1e-9;  // the U D^-1 U^T term explodes
  EXPECT_FALSE(check(s.K, s.L, tiny).certified);
  Eigen::VectorXd huge = D;
  huge(2) *= 1e9;  // the V^T D V term explodes
  EXPECT_FALSE(check(s.K, s.L, huge).certified);
  EXPECT_FALSE(check(s.K, s.L, D.head(D.size() - 1)).certified);
  EXPECT_FALSE(check(s.K, 0.0 * s.L, D).certified);
  EXPECT_FALSE(check(-s.K, s.L, D).certified);
  EXPECT_TRUE(check(s.K, s.L, D).certified);
  // Step 1 likewise.
  Eigen::VectorXd dc = d.run.multiplierController;
  dc(0) = -dc(0);
  EXPECT_FALSE(relax::certifyControllerRelaxed(d.poly, costOf(d), s.K, s.PcStateFeedback, dc, vm).certified);
  EXPECT_TRUE(relax::certifyControllerRelaxed(d.poly, costOf(d), s.K, s.PcStateFeedback, d.run.multiplierController, vm).certified);
}

// Step 2 with Pc restricted to alpha times step 1's Pc (what large plants solve): a
// restriction, so the relaxation's proof and the vertex check both still hold.
TEST(Relaxation, RestrictedPcStepTwoIsProvenAtTheVertices) {
  const Spec spec = parseSpec(bench::chainSpec(2), "chain2.toml");
  const Polytope poly = buildPolytope(spec);
  const synth::CostWeight weight = synth::makeCostWeight(spec.design);
  const synth::DesignData data = synth::makeDesignData(spec, poly, weight);
  const auto solver = solver::makeCsdpSolver();
  const relax::RelaxedController c = relax::solveControllerRelaxed(data, *solver, {});
  ASSERT_TRUE(c.outcome.ok());
  const MatrixXd shape = 0.5 * (c.W.inverse() + c.W.inverse().transpose());
  const relax::RelaxedObserver o = relax::solveObserverRelaxed(data, c.K, *solver, {}, &shape);
  ASSERT_TRUE(o.outcome.ok());
  const double alpha = o.Pc(0, 0) / shape(0, 0);
  EXPECT_GT(alpha, 0.0);
  EXPECT_LE((o.Pc - alpha * shape).norm(), 1e-12 * o.Pc.norm());
  const verify::CostTerms cost{weight.M, weight.Mplus, spec.design.decayRate};
  const double vm = spec.design.verifyMargin;
  const verify::Certificate relaxed = relax::certifyAugmentedRelaxed(poly, cost, c.K, o.L, o.Pc, o.P0, o.multiplier, vm);
  EXPECT_TRUE(relaxed.certified) << (relaxed.failures.empty() ? "" : relaxed.failures.front());
  const verify::Certificate vertices = verify::certifyAugmented(poly, cost, c.K, o.L, o.Pc, o.P0, vm);
  EXPECT_TRUE(vertices.certified) << (vertices.failures.empty() ? "" : vertices.failures.front());
}

// Gains from a file without their multiplier (verify): one is searched for with K, L, Pc
// and P0 fixed, and the exact proof accepts the design's and refuses broken gains.
TEST(Relaxation, MultiplierSearchedForFixedGainsIsProvenOrRefused) {
  const Designed d = design(bench::chainSpec(2), "d-scaling");
  ASSERT_TRUE(d.run.augmented.certified);
  const synth::Synthesis& s = d.run.design;
  const synth::DesignData data = synth::makeDesignData(d.spec, d.poly, s.cost);
  const auto solver = solver::makeCsdpSolver();
  const Eigen::VectorXd D = relax::findAugmentedMultiplier(data, s.K, s.L, s.Pc, s.P0, *solver, {});
  ASSERT_EQ(D.size(), d.run.multiplierAugmented.size());
  const double vm = d.spec.design.verifyMargin;
  const verify::Certificate found = relax::certifyAugmentedRelaxed(d.poly, costOf(d), s.K, s.L, s.Pc, s.P0, D, vm);
  EXPECT_TRUE(found.certified) << (found.failures.empty() ? "" : found.failures.front());
  const Eigen::VectorXd broken = relax::findAugmentedMultiplier(data, s.K, -s.L, s.Pc, s.P0, *solver, {});
  if (broken.size() > 0) {
    EXPECT_FALSE(relax::certifyAugmentedRelaxed(d.poly, costOf(d), s.K, -s.L, s.Pc, s.P0, broken, vm).certified);
  }
}

// gains.json carries what verify needs to prove a relaxed design without its vertices.
TEST(Relaxation, GainsFileCarriesTheRelaxationAndItsMultiplier) {
  const Designed d = design(bench::chainSpec(2), "d-scaling");
  ASSERT_TRUE(d.run.augmented.certified);
  const int n = d.spec.n(), m = d.spec.m(), p = d.spec.p();
  const io::Gains g = io::parseGains(io::gainsJson(d.spec, d.run), "gains.json", n, m, p);
  EXPECT_EQ(g.relaxation, "d-scaling");
  ASSERT_TRUE(g.multiplier.has_value());
  EXPECT_EQ(*g.multiplier, d.run.multiplierAugmented);
  const Designed v = design(bench::chainSpec(1), "vertices");
  const io::Gains gv = io::parseGains(io::gainsJson(v.spec, v.run), "gains.json", v.spec.n(), v.spec.m(), v.spec.p());
  EXPECT_EQ(gv.relaxation, "vertices");
  EXPECT_FALSE(gv.multiplier.has_value());
  EXPECT_THROW(io::parseGains(R"({"K": [[1]], "L": [[1]], "multiplier": [1]})", "g.json", 1, 1, 1), InputError);
}

TEST(Relaxation, AutoKeepsVerticesWhereCheap) {
  const Spec robot = parseSpec(test::robotSpecText(), "robot.toml");
  EXPECT_EQ(relax::chooseRelaxation(robot, buildPolytope(robot)).relaxation, "vertices");
  const Spec chain = parseSpec(bench::chainSpec(3), "chain3.toml");
  EXPECT_EQ(relax::chooseRelaxation(chain, buildPolytope(chain)).relaxation, "d-scaling");
}

// Largest eigenvalue over the vertex blocks of the augmented certificate, in double and
// from the formula (docs/method.md), sharing no code with verify/: an independent witness.
double largestVertexEigenvalue(const Designed& d, const MatrixXd& L) {
  const synth::Synthesis& s = d.run.design;
  const Polytope& poly = d.poly;
  const Eigen::Index n = poly.A.rows(), m = poly.B.cols();
  MatrixXd t = MatrixXd::Zero(n + m, 2 * n);
  t.topLeftCorner(n, n).setIdentity();
  t.bottomLeftCorner(m, n) = -s.K;
  t.bottomRightCorner(m, n) = s.K;
  const MatrixXd qt = t.transpose() * s.cost.Mplus * t;
  const double mu = d.spec.design.decayRate;
  double out = -std::numeric_limits<double>::infinity();
  for (int ac = 0; ac < poly.fVertexCount(); ++ac)
    for (int ao = 0; ao < poly.fVertexCount(); ++ao)
      for (int b = 0; b < poly.gVertexCount(); ++b) {
        const MatrixXd acl = poly.vertexA(static_cast<unsigned>(ac)) - poly.B * s.K;
        const MatrixXd aol = poly.vertexA(static_cast<unsigned>(ao)) - L * poly.vertexG(static_cast<unsigned>(b));
        MatrixXd blk(2 * n, 2 * n);
        const MatrixXd pcbk = s.Pc * poly.B * s.K;
        blk << s.Pc * acl + acl.transpose() * s.Pc + 2 * mu * s.Pc, pcbk, pcbk.transpose(),
            s.P0 * aol + aol.transpose() * s.P0 + 2 * mu * s.P0;
        blk += qt;
        out = std::max(out, Eigen::SelfAdjointEigenSolver<MatrixXd>(blk, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff());
      }
  return out;
}

// A certificate holds for a neighbourhood of its gains, so a perturbed L may rightly still
// be certified (one entry times 1.5 is); what must never happen is the relaxation's proof
// accepting an L whose vertex blocks are not all negative definite. Each perturbation is
// judged three ways: the relaxation's exact proof, the exact vertex check, and double
// eigenvalues of the vertex blocks (an independent witness, used only where its sign is
// far from the rounding level).
TEST(Relaxation, PerturbedGainIsCertifiedOnlyWhereEveryVertexHolds) {
  const Designed d = design(bench::chainSpec(2), "d-scaling");
  ASSERT_TRUE(d.run.augmented.certified);
  const synth::Synthesis& s = d.run.design;
  const double vm = d.spec.design.verifyMargin;
  const Eigen::VectorXd D = d.run.multiplierAugmented;
  ASSERT_EQ(s.L.size(), 32);
  struct Case {
    Eigen::Index entry;
    double factor;
    bool relaxed, vertices;  // expected: certified by the relaxation, by the vertices
  };
  // Measured on this design: room for 1.5 x entry 0 (about 100); 3 x entry 10 breaks some
  // vertex; 100 x entry 0 holds at the vertices but is beyond the relaxation (it is
  // sufficient, not necessary); flipping entry 9 breaks it.
  for (const Case c : {Case{0, 1.5, true, true}, Case{10, 3.0, false, false}, Case{0, 100.0, false, true},
                       Case{9, -1.0, false, false}}) {
    MatrixXd L = s.L;
    L(c.entry) *= c.factor;
    const verify::Certificate relaxed = relax::certifyAugmentedRelaxed(d.poly, costOf(d), s.K, L, s.Pc, s.P0, D, vm);
    const verify::Certificate vertices = verify::certifyAugmented(d.poly, costOf(d), s.K, L, s.Pc, s.P0, vm);
    const double witness = largestVertexEigenvalue(d, L);
    SCOPED_TRACE("L entry " + std::to_string(c.entry) + " x " + std::to_string(c.factor) + ", largest eigenvalue " +
                 std::to_string(witness));
    EXPECT_EQ(relaxed.certified, c.relaxed);
    EXPECT_EQ(vertices.certified, c.vertices);
    if (relaxed.certified) {
      EXPECT_TRUE(vertices.certified);  // the lemma: relaxation => vertices
    }
    EXPECT_EQ(witness < 0.0, c.vertices);
    if (!c.vertices) {
      EXPECT_EQ(vertices.worst, verify::CheckResult::NotDefinite);
    }
  }
}

}  // namespace
}  // namespace obsctl
