#include <gtest/gtest.h>

#include "../test_specs.hpp"
#include "synth/synthesis.hpp"
#include "verify/certificate.hpp"

namespace obsctl {
namespace {

Eigen::MatrixXd paperK() {
  Eigen::MatrixXd k(1, 4);
  k << -40.0473, -17.8391, -6.6076, 42.08;
  return k;
}

Eigen::MatrixXd paperL() {
  Eigen::MatrixXd l(4, 2);
  l << 0.0495, -1.8578, 0.0385, 21.3563, -0.0259, -3.0453, -0.0505, -3.0309;
  return l;
}

// CSDP's Lyapunov matrix for the paper's K on the robot spec's polytope, and what it was found on.
struct PaperControllerSearch {
  Polytope poly;
  synth::CostWeight w;
  synth::LyapunovSearch found;
};

PaperControllerSearch searchPaperController() {
  const Spec spec = parseSpec(test::robotSpecText(), "t.toml");
  PaperControllerSearch s{buildPolytope(spec), synth::makeCostWeight(spec.design), {}};
  const auto solver = solver::makeCsdpSolver();
  s.found = synth::findControllerLyapunov(synth::makeDesignData(spec, s.poly, s.w), paperK(), *solver, {});
  return s;
}

TEST(Audit, PaperControllerStabilisesEveryVertex) {
  const Polytope poly = buildPolytope(parseSpec(test::robotSpecText(), "t.toml"));
  const auto modes = verify::controllerModes(poly, paperK());
  ASSERT_EQ(modes.size(), 2U);
  double worst = -1e300;
  for (const auto& m : modes) worst = std::max(worst, m.spectralAbscissa);
  EXPECT_NEAR(worst, -0.32, 0.01);  // docs/method.md, Facts about the paper's example
}

TEST(Audit, PaperObserverIsUnstableAtBEqualsMinusTwo) {
  const Polytope poly = buildPolytope(parseSpec(test::robotSpecText(), "t.toml"));
  const auto modes = verify::observerModes(poly, paperL());
  ASSERT_EQ(modes.size(), 4U);
  for (const auto& m : modes) {
    const bool atMinusTwo = m.label.find("b=-2") != std::string::npos;
    if (atMinusTwo) {
      EXPECT_NEAR(m.spectralAbscissa, 39.2, 0.2) << m.label;
    } else {
      EXPECT_LT(m.spectralAbscissa, 0.0) << m.label;
    }
  }
}

TEST(Certificate, AFoundLyapunovMatrixForThePaperControllerIsProvenExactly) {
  const PaperControllerSearch s = searchPaperController();
  const auto& [poly, w, found] = s;
  ASSERT_TRUE(found.outcome.ok()) << found.outcome.solve.message;
  const verify::Certificate cert = verify::certifyController(poly, {w.M, w.Mplus, 0.0}, paperK(), found.P, 1e-9);
  EXPECT_TRUE(cert.certified) << (cert.failures.empty() ? "" : cert.failures[0]);
  for (const auto& v : cert.vertices) {
    EXPECT_GT(v.margin, 0.0);
    EXPECT_LE(v.margin, -v.largestEigenvalue * (1 + 1e-9)) << "the proven margin cannot beat the eigenvalue";
  }
}

TEST(Certificate, ATamperedLyapunovMatrixFails) {
  const PaperControllerSearch s = searchPaperController();
  const auto& [poly, w, found] = s;
  ASSERT_TRUE(found.outcome.ok());
  Eigen::MatrixXd bad = found.P;
  bad(0, 0) = -bad(0, 0);
  const verify::Certificate cert = verify::certifyController(poly, {w.M, w.Mplus, 0.0}, paperK(), bad, 1e-9);
  EXPECT_FALSE(cert.certified);
  EXPECT_FALSE(cert.failures.empty());
}

TEST(Certificate, SingleVertexLinearObserverKnownAnswer) {
  // A - L C = [[-3, 1], [-2, 0]] has eigenvalues -1 and -2. P0 = I fails (He(A - L C) has
  // a positive eigenvalue); the Lyapunov solution of He(P0 (A - L C)) = -I passes.
  Polytope poly;
  poly.A = (Eigen::MatrixXd(2, 2) << 0, 1, 0, 0).finished();
  poly.B = (Eigen::MatrixXd(2, 1) << 0, 1).finished();
  poly.C = (Eigen::MatrixXd(1, 2) << 1, 0).finished();
  const Eigen::MatrixXd L = (Eigen::MatrixXd(2, 1) << 3, 2).finished();
  EXPECT_FALSE(verify::certifyObserver(poly, 0.0, L, Eigen::MatrixXd::Identity(2, 2), 1e-9).certified);
  // P0 solves P0 (A-LC) + (A-LC)^T P0 = -I exactly: P0 = [[1/3, -1/2], [-1/2, 5/4]] / ... :
  // with p11 = 1/3, p12 = -1/2 ... checked numerically here instead of by hand.
  const Eigen::MatrixXd M = poly.A - L * poly.C;
  Eigen::Matrix3d sys;  // unknowns p11, p12, p22 of the symmetric P0
  sys << 2 * M(0, 0), 2 * M(1, 0), 0, M(0, 1), M(0, 0) + M(1, 1), M(1, 0), 0, 2 * M(0, 1), 2 * M(1, 1);
  const Eigen::Vector3d p = sys.colPivHouseholderQr().solve(Eigen::Vector3d(-1, 0, -1));
  const Eigen::MatrixXd P0 = (Eigen::MatrixXd(2, 2) << p(0), p(1), p(1), p(2)).finished();
  const verify::Certificate cert = verify::certifyObserver(poly, 0.0, L, P0, 1e-9);
  EXPECT_TRUE(cert.certified) << (cert.failures.empty() ? "" : cert.failures[0]);
  ASSERT_EQ(cert.vertices.size(), 1U);
  EXPECT_NEAR(cert.vertices[0].largestEigenvalue, -1.0, 1e-12);
  // decay rate 0.5 still holds (eigenvalues -1, -2), 1.5 does not
  EXPECT_FALSE(verify::certifyObserver(poly, 1.5, L, P0, 1e-9).certified);
}

// One vertex (no polytope coordinates), C = 0 and L = 0: the observer block is He(P0 A), so
// a diagonal A and P0 give a block whose sign and margin are known by hand.
Polytope diagonalPlant(double a1, double a2) {
  Polytope poly;
  poly.A = (Eigen::MatrixXd(2, 2) << a1, 0, 0, a2).finished();
  poly.B = Eigen::MatrixXd::Zero(2, 1);
  poly.C = Eigen::MatrixXd::Zero(1, 2);
  return poly;
}

TEST(Certificate, ADefiniteButThinBlockIsThinMarginNotNotDefinite) {
  // He(A) = diag(-2, -2e-3): proven negative definite, relative margin about 1e-3.
  const Polytope poly = diagonalPlant(-1.0, -1e-3);
  const Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 1);
  const Eigen::MatrixXd P0 = Eigen::MatrixXd::Identity(2, 2);

  const verify::Certificate thin = verify::certifyObserver(poly, 0.0, L, P0, 1e-2);
  ASSERT_EQ(thin.vertices.size(), 1U);
  EXPECT_EQ(thin.vertices[0].result, verify::CheckResult::ThinMargin);
  EXPECT_FALSE(thin.vertices[0].ok());
  EXPECT_NEAR(thin.vertices[0].relativeMargin, 1e-3, 1e-6);
  EXPECT_EQ(thin.worst, verify::CheckResult::ThinMargin);
  EXPECT_FALSE(thin.certified);
  ASSERT_EQ(thin.failures.size(), 1U);

  // The same block passes a requirement below its margin.
  const verify::Certificate proven = verify::certifyObserver(poly, 0.0, L, P0, 1e-4);
  ASSERT_EQ(proven.vertices.size(), 1U);
  EXPECT_EQ(proven.vertices[0].result, verify::CheckResult::Proven);
  EXPECT_EQ(proven.worst, verify::CheckResult::Proven);
  EXPECT_TRUE(proven.certified);
}

TEST(Certificate, AnIndefiniteBlockIsNotDefiniteWhateverTheRequiredMargin) {
  // He(A) = diag(-2, 2e-3): one positive eigenvalue, so no margin at all.
  const Polytope poly = diagonalPlant(-1.0, 1e-3);
  const Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2, 1);
  for (double required : {1e-2, 1e-12}) {
    const verify::Certificate cert =
        verify::certifyObserver(poly, 0.0, L, Eigen::MatrixXd::Identity(2, 2), required);
    ASSERT_EQ(cert.vertices.size(), 1U);
    EXPECT_EQ(cert.vertices[0].result, verify::CheckResult::NotDefinite) << required;
    EXPECT_LT(cert.vertices[0].margin, 0.0);
    EXPECT_EQ(cert.worst, verify::CheckResult::NotDefinite);
    EXPECT_FALSE(cert.certified);
  }
}

TEST(Certificate, AThinVertexWithAnIndefiniteLyapunovMatrixIsNotDefinite) {
  // P0 = diag(1, -1) turns the unstable mode's block negative: He(P0 A) = diag(-2, -2e-3) is
  // thin at the vertex, but P0 > 0 fails, so the certificate as a whole proves nothing.
  const Polytope poly = diagonalPlant(-1.0, 1e-3);
  const Eigen::MatrixXd P0 = (Eigen::MatrixXd(2, 2) << 1, 0, 0, -1).finished();
  const verify::Certificate cert = verify::certifyObserver(poly, 0.0, Eigen::MatrixXd::Zero(2, 1), P0, 1e-2);
  ASSERT_EQ(cert.vertices.size(), 1U);
  EXPECT_EQ(cert.vertices[0].result, verify::CheckResult::ThinMargin);
  EXPECT_EQ(cert.worst, verify::CheckResult::NotDefinite);
  EXPECT_FALSE(cert.certified);
  EXPECT_EQ(cert.failures.size(), 2U);  // P0, and the thin vertex
}

}  // namespace
}  // namespace obsctl
