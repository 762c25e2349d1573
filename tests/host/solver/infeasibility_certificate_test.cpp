// The exact check of a claimed certificate of infeasibility: it proves what is true, and
// rejects approximate or wrong certificates, including CSDP's claims about feasible LMIs.
#include <gtest/gtest.h>

#include "solver/infeasibility_certificate.hpp"
#include "solver/sdp.hpp"
#include "test_support.hpp"

namespace obsctl::solver {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using namespace test;  // makeBlock, scalar

// y >= 1 and -y >= 0: X = (1, 1) gives tr(F_y X) = 1 - 1 = 0 and tr(F0 X) = -1.
SdpProblem contradiction() {
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Zero(1);
  p.blocks.push_back(makeBlock(scalar(-1), {{0, scalar(1)}}));
  p.blocks.push_back(makeBlock(scalar(0), {{0, scalar(-1)}}));
  return p;
}

// [[y, 1], [1, y]] >= 0 and y <= 0.5: infeasible, since y >= 1 is needed. X = ([[1, -1], [-1, 1]] / 2, 1)
// has tr(F_y X) = 1 - 1 = 0 and tr(F0 X) = -1 + 0.5 = -0.5.
SdpProblem matrixContradiction() {
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Zero(1);
  MatrixXd off(2, 2);
  off << 0, 1, 1, 0;
  p.blocks.push_back(makeBlock(off, {{0, MatrixXd::Identity(2, 2)}}));
  p.blocks.push_back(makeBlock(scalar(0.5), {{0, scalar(-1)}}));
  return p;
}

TEST(InfeasibilityCertificate, ExactCertificateIsProven) {
  const InfeasibilityProof proof = checkInfeasibilityCertificate(contradiction(), {scalar(1), scalar(1)});
  EXPECT_TRUE(proof.proven) << proof.account;
}

TEST(InfeasibilityCertificate, PerturbedCertificateIsCorrectedAndProven) {
  // Off by 1e-9 in the equality, as a solver's would be.
  const InfeasibilityProof proof = checkInfeasibilityCertificate(contradiction(), {scalar(1), scalar(1 + 1e-9)});
  EXPECT_TRUE(proof.proven) << proof.account;
  MatrixXd x(2, 2);
  x << 0.5, -0.5 + 1e-10, -0.5 + 1e-10, 0.5;
  const InfeasibilityProof matrix = checkInfeasibilityCertificate(matrixContradiction(), {x, scalar(1)});
  EXPECT_TRUE(matrix.proven) << matrix.account;
}

TEST(InfeasibilityCertificate, WrongSignIsRejected) {
  // tr(F_y X) = 0 but tr(F0 X) = +1: proves nothing.
  SdpProblem p = contradiction();
  p.blocks[0].constant = scalar(1);
  const InfeasibilityProof proof = checkInfeasibilityCertificate(p, {scalar(1), scalar(1)});
  EXPECT_FALSE(proof.proven) << proof.account;
}

TEST(InfeasibilityCertificate, FeasibleLmiHasNoCertificate) {
  // y >= 1 and y <= 2 is feasible; any X >= 0 with tr(F_y X) = 0 has x1 = x2, so tr(F0 X) = x2 >= 0.
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Zero(1);
  p.blocks.push_back(makeBlock(scalar(-1), {{0, scalar(1)}}));
  p.blocks.push_back(makeBlock(scalar(2), {{0, scalar(-1)}}));
  for (const double second : {1.0, 0.5, 1e-3})
    EXPECT_FALSE(checkInfeasibilityCertificate(p, {scalar(1), scalar(second)}).proven) << second;
}

TEST(InfeasibilityCertificate, MalformedInputIsNotProven) {
  EXPECT_FALSE(checkInfeasibilityCertificate(contradiction(), {scalar(1)}).proven);
  EXPECT_FALSE(checkInfeasibilityCertificate(contradiction(), {scalar(1), MatrixXd::Identity(2, 2)}).proven);
  EXPECT_FALSE(checkInfeasibilityCertificate(contradiction(), {scalar(1), scalar(1)}, 0).proven);
}

TEST(InfeasibilityCertificate, CsdpCertificatesAreReturnedAndChecked) {
  const auto solver = makeCsdpSolver();
  for (const SdpProblem& p : {contradiction(), matrixContradiction()}) {
    const SdpResult r = solver->solve(p, {});
    ASSERT_EQ(r.status, SdpStatus::Infeasible) << r.message;
    ASSERT_EQ(r.X.size(), p.blocks.size());
    EXPECT_TRUE(r.infeasibilityProven) << r.certificateCheck;
    SdpOptions unchecked;
    unchecked.checkInfeasibility = false;
    const SdpResult u = solver->solve(p, unchecked);
    EXPECT_FALSE(u.infeasibilityProven);
    EXPECT_NE(u.certificateCheck.find("not checked"), std::string::npos) << u.certificateCheck;
  }
}

TEST(InfeasibilityCertificate, SolvedProblemsReturnXAndZ) {
  // minimise y s.t. y >= 1: Z = F(y) = y - 1 ~ 0 and X ~ 1 (the dual multiplier).
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Ones(1);
  p.blocks.push_back(makeBlock(scalar(-1), {{0, scalar(1)}}));
  const SdpResult r = makeCsdpSolver()->solve(p, {});
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  ASSERT_EQ(r.X.size(), 1u);
  ASSERT_EQ(r.Z.size(), 1u);
  EXPECT_NEAR(r.X[0](0, 0), 1.0, 1e-6);
  // Z is CSDP's own iterate: F(y) only to its dual feasibility tolerance (atytol = 1e-8,
  // relative to 1 + ||C||).
  EXPECT_NEAR(r.Z[0](0, 0), r.y[0] - 1.0, 2e-8 * (1.0 + 1.0));
  EXPECT_FALSE(r.infeasibilityProven);
}

}  // namespace
}  // namespace obsctl::solver
