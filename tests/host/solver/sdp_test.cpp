#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "solver/sdp.hpp"
#include "test_support.hpp"

namespace obsctl::solver {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using test::makeBlock;
using test::scalar;

MatrixXd sym2(double a, double b, double c) {
  MatrixXd m(2, 2);
  m << a, b, b, c;
  return m;
}

SdpResult solve(const SdpProblem& p, const SdpOptions& options = {}) { return makeCsdpSolver()->solve(p, options); }

// minimise t  s.t.  [[t, 1], [1, 1]] >= 0: t >= 1.
SdpProblem schurProblem() {
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Ones(1);
  p.blocks.push_back(makeBlock(sym2(0, 1, 1), {{0, sym2(1, 0, 0)}}));
  return p;
}

// Lowest eigenvalue of the LMI block evaluated at y.
double lowestEigenvalue(const LmiBlock& block, const VectorXd& y) {
  MatrixXd f = block.constant;
  for (const auto& [var, m] : block.coefficients) f += y[var] * MatrixXd(m);
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(f).eigenvalues()[0];
}

TEST(SdpStatus, ToStringNamesEveryStatus) {
  EXPECT_EQ(toString(SdpStatus::Optimal), "optimal");
  EXPECT_EQ(toString(SdpStatus::NearOptimal), "near-optimal");
  EXPECT_EQ(toString(SdpStatus::Infeasible), "infeasible");
  EXPECT_EQ(toString(SdpStatus::Unbounded), "unbounded");
  EXPECT_EQ(toString(SdpStatus::MaxIterations), "max-iterations");
  EXPECT_EQ(toString(SdpStatus::NumericalFailure), "numerical-failure");
  EXPECT_EQ(toString(SdpStatus::Crashed), "crashed");
}

TEST(CsdpSolver, SchurComplementGivesOne) {
  const SdpResult r = solve(schurProblem());
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  EXPECT_EQ(r.solverCode, 0);
  ASSERT_EQ(r.y.size(), 1);
  EXPECT_NEAR(r.y[0], 1.0, 1e-6);
  EXPECT_NEAR(r.dualObjective, 1.0, 1e-6);
  EXPECT_NEAR(r.primalObjective, 1.0, 1e-6);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GE(r.seconds, 0.0);
  EXPECT_NE(r.message.find("CSDP code 0"), std::string::npos) << r.message;
  EXPECT_EQ(r.message.find('\n'), std::string::npos);
}

TEST(CsdpSolver, MaximumEigenvalue) {
  MatrixXd m(3, 3);
  m << 2, 1, 0, 1, 2, 1, 0, 1, 2;  // eigenvalues 2 - sqrt 2, 2, 2 + sqrt 2
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Ones(1);
  p.blocks.push_back(makeBlock(-m, {{0, MatrixXd::Identity(3, 3)}}));  // t I - M >= 0
  const SdpResult r = solve(p);
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.y[0], 2.0 + std::sqrt(2.0), 1e-6);
}

TEST(CsdpSolver, LyapunovCertificateForStableMatrix) {
  MatrixXd a(2, 2);
  a << 0, 1, -2, -3;  // eigenvalues -1, -2
  const MatrixXd e[3] = {sym2(1, 0, 0), sym2(0, 1, 0), sym2(0, 0, 1)};  // P = sum p_i E_i
  SdpProblem p;
  p.numVariables = 3;
  p.objective = VectorXd(3);
  p.objective << 1, 0, 1;  // trace P
  std::vector<std::pair<int, MatrixXd>> pGeI;
  std::vector<std::pair<int, MatrixXd>> decay;
  for (int i = 0; i < 3; ++i) {
    pGeI.emplace_back(i, e[i]);
    decay.emplace_back(i, -(a.transpose() * e[i] + e[i] * a));
  }
  p.blocks.push_back(makeBlock(-MatrixXd::Identity(2, 2), pGeI));   // P - I >= 0
  p.blocks.push_back(makeBlock(-MatrixXd::Identity(2, 2), decay));  // -(A^T P + P A) - I >= 0
  const SdpResult r = solve(p);
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  const MatrixXd pm = sym2(r.y[0], r.y[1], r.y[2]);
  const Eigen::VectorXd pEig = Eigen::SelfAdjointEigenSolver<MatrixXd>(pm).eigenvalues();
  const Eigen::VectorXd lyap = Eigen::SelfAdjointEigenSolver<MatrixXd>(a.transpose() * pm + pm * a).eigenvalues();
  EXPECT_GT(pEig[0], 1.0 - 1e-6);
  EXPECT_LT(lyap[1], -1.0 + 1e-6);
  EXPECT_LT(lyap[1], 0.0);
  EXPECT_NEAR(r.dualObjective, pm.trace(), 1e-9);
}

TEST(CsdpSolver, MultiBlockProblem) {
  // minimise y1 + y2  s.t.  y1 >= 1,  [[y2, 1], [1, y1]] >= 0: optimum y = (1, 1), value 2.
  SdpProblem p;
  p.numVariables = 2;
  p.objective = VectorXd::Ones(2);
  p.blocks.push_back(makeBlock(scalar(-1), {{0, scalar(1)}}));
  p.blocks.push_back(makeBlock(sym2(0, 1, 0), {{0, sym2(0, 0, 1)}, {1, sym2(1, 0, 0)}}));
  const SdpResult r = solve(p);
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.y[0], 1.0, 1e-3);  // the objective is flat to second order here
  EXPECT_NEAR(r.y[1], 1.0, 1e-3);
  EXPECT_NEAR(r.dualObjective, 2.0, 1e-6);
  for (const LmiBlock& block : p.blocks) EXPECT_GT(lowestEigenvalue(block, r.y), -1e-7);
}

SdpProblem contradiction(double cost) {
  // y >= 1 and -y >= 0.
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Constant(1, cost);
  p.blocks.push_back(makeBlock(scalar(-1), {{0, scalar(1)}}));
  p.blocks.push_back(makeBlock(scalar(0), {{0, scalar(-1)}}));
  return p;
}

TEST(CsdpSolver, ContradictionIsInfeasible) {
  for (double cost : {0.0, 1.0, -1.0}) {
    const SdpResult r = solve(contradiction(cost));
    EXPECT_EQ(r.status, SdpStatus::Infeasible) << "cost " << cost << ": " << r.message;
    EXPECT_EQ(r.y.size(), 0);
  }
}

TEST(CsdpSolver, InfeasibleIsCode2WithCertificateMessage) {
  const SdpResult r = solve(contradiction(0.0));
  ASSERT_EQ(r.status, SdpStatus::Infeasible) << r.message;
  EXPECT_EQ(r.solverCode, 2);
  EXPECT_NE(r.message.find("CSDP code 2"), std::string::npos) << r.message;
}

// minimise -y subject to one block.
SdpProblem minimiseMinusY(const LmiBlock& block) {
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Constant(1, -1.0);
  p.blocks.push_back(block);
  return p;
}

TEST(CsdpSolver, UnboundedBelow) {
  // minimise -y  s.t.  diag(1, y) >= 0.
  const SdpResult r = solve(minimiseMinusY(makeBlock(sym2(1, 0, 0), {{0, sym2(0, 0, 1)}})));
  EXPECT_EQ(r.status, SdpStatus::Unbounded) << r.message;
  EXPECT_EQ(r.solverCode, 1);
  EXPECT_NE(r.message.find("feasibility check"), std::string::npos) << r.message;
}

TEST(CsdpSolver, UnboundedWithZeroConstant) {
  // minimise -y  s.t.  y >= 0: C = 0 is CSDP's "pure primal feasibility" case.
  const SdpResult r = solve(minimiseMinusY(makeBlock(scalar(0), {{0, scalar(1)}})));
  EXPECT_EQ(r.status, SdpStatus::Unbounded) << r.message;
}

TEST(CsdpSolver, ZeroObjectiveFindsAFeasiblePoint) {
  // [[y, 1], [1, y]] >= 0 means y >= 1.
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Zero(1);
  p.blocks.push_back(makeBlock(sym2(0, 1, 0), {{0, MatrixXd::Identity(2, 2)}}));
  const SdpResult r = solve(p);
  ASSERT_TRUE(r.status == SdpStatus::Optimal || r.status == SdpStatus::NearOptimal) << r.message;
  EXPECT_GT(lowestEigenvalue(p.blocks[0], r.y), -1e-7);
}

TEST(CsdpSolver, VariableInNoBlockWithZeroCostIsZero) {
  SdpProblem p = schurProblem();
  p.numVariables = 3;
  p.objective = VectorXd::Zero(3);
  p.objective[0] = 1.0;
  // Variable 2 is listed with an all-zero coefficient: as good as absent.
  p.blocks[0].coefficients.emplace_back(2, MatrixXd::Zero(2, 2).sparseView());
  const SdpResult r = solve(p);
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  ASSERT_EQ(r.y.size(), 3);
  EXPECT_NEAR(r.y[0], 1.0, 1e-6);
  EXPECT_EQ(r.y[1], 0.0);
  EXPECT_EQ(r.y[2], 0.0);
}

TEST(CsdpSolver, VariableInNoBlockWithCostIsUnboundedOrInfeasible) {
  SdpProblem p = schurProblem();
  p.numVariables = 2;
  p.objective = VectorXd::Ones(2);
  SdpResult r = solve(p);
  EXPECT_EQ(r.status, SdpStatus::Unbounded) << r.message;

  p = contradiction(1.0);
  p.numVariables = 2;
  p.objective = VectorXd::Ones(2);
  r = solve(p);
  EXPECT_EQ(r.status, SdpStatus::Infeasible) << r.message;
}

TEST(CsdpSolver, NoVariableInAnyBlockChecksTheConstant) {
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Zero(1);
  p.blocks.push_back(makeBlock(MatrixXd::Identity(2, 2), {}));
  SdpResult r = solve(p);
  EXPECT_EQ(r.status, SdpStatus::Optimal) << r.message;
  ASSERT_EQ(r.y.size(), 1);
  EXPECT_EQ(r.y[0], 0.0);

  p.blocks[0].constant = sym2(1, 0, -1);
  r = solve(p);
  EXPECT_EQ(r.status, SdpStatus::Infeasible) << r.message;

  p.blocks[0].constant = MatrixXd::Identity(2, 2);
  p.objective[0] = 2.0;
  r = solve(p);
  EXPECT_EQ(r.status, SdpStatus::Unbounded) << r.message;
}

TEST(CsdpSolver, IterationLimitIsReported) {
  MatrixXd m(3, 3);
  m << 2, 1, 0, 1, 2, 1, 0, 1, 2;
  SdpProblem p;
  p.numVariables = 1;
  p.objective = VectorXd::Ones(1);
  p.blocks.push_back(makeBlock(-m, {{0, MatrixXd::Identity(3, 3)}}));
  SdpOptions options;
  options.maxIterations = 2;
  const SdpResult r = solve(p, options);
  EXPECT_EQ(r.status, SdpStatus::MaxIterations) << r.message;
  EXPECT_EQ(r.solverCode, 4);
  EXPECT_EQ(r.iterations, 2);
}

TEST(CsdpSolver, LooserToleranceTakesFewerIterations) {
  SdpOptions loose;
  loose.tolerance = 1e-3;
  const SdpResult tight = solve(schurProblem());
  const SdpResult coarse = solve(schurProblem(), loose);
  ASSERT_EQ(coarse.status, SdpStatus::Optimal) << coarse.message;
  EXPECT_LT(coarse.iterations, tight.iterations);
  EXPECT_NEAR(coarse.y[0], 1.0, 1e-2);
}

TEST(CsdpSolver, RejectsMalformedProblems) {
  SdpProblem empty;
  EXPECT_THROW(solve(empty), std::invalid_argument);

  SdpProblem noBlocks;
  noBlocks.numVariables = 1;
  noBlocks.objective = VectorXd::Ones(1);
  EXPECT_THROW(solve(noBlocks), std::invalid_argument);

  SdpProblem p = schurProblem();
  p.objective = VectorXd::Ones(2);
  EXPECT_THROW(solve(p), std::invalid_argument);

  p = schurProblem();
  p.blocks[0].coefficients[0].first = 1;
  EXPECT_THROW(solve(p), std::invalid_argument);

  p = schurProblem();
  p.blocks[0].constant(0, 1) = 2.0;  // not symmetric
  EXPECT_THROW(solve(p), std::invalid_argument);

  p = schurProblem();
  p.blocks[0].coefficients[0].second = MatrixXd::Identity(3, 3).sparseView();
  EXPECT_THROW(solve(p), std::invalid_argument);

  p = schurProblem();
  p.blocks[0].constant(0, 0) = std::nan("");
  EXPECT_THROW(solve(p), std::invalid_argument);

  SdpOptions bad;
  bad.maxIterations = 0;
  EXPECT_THROW(solve(schurProblem(), bad), std::invalid_argument);
}

TEST(CsdpSolver, SymmetrisesRoundingAsymmetry) {
  SdpProblem p = schurProblem();
  p.blocks[0].constant(0, 1) += 1e-14;
  const SdpResult r = solve(p);
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.y[0], 1.0, 1e-6);
}

class WorkingDirectory : public ::testing::Test {
 protected:
  void SetUp() override { saved_ = std::filesystem::current_path(); }
  void TearDown() override { std::filesystem::current_path(saved_); }
  std::filesystem::path saved_;
};

TEST_F(WorkingDirectory, ParamFileInCurrentDirectoryHasNoEffect) {
  test::ScratchDir dir;
  {
    std::ofstream param(dir.path() / "param.csdp");
    param << "axtol=1.0e3\natytol=1.0e3\nobjtol=1.0e3\nmaxiter=1\nprintlevel=9\nminstepfrac=0.01\n";
  }
  std::filesystem::current_path(dir.path());
  test::FdCapture out(STDOUT_FILENO);
  test::FdCapture err(STDERR_FILENO);
  const SdpResult r = solve(schurProblem());
  const std::string printed = out.text() + err.text();
  ASSERT_EQ(r.status, SdpStatus::Optimal) << r.message;
  EXPECT_NEAR(r.y[0], 1.0, 1e-6);
  EXPECT_GT(r.iterations, 1);
  EXPECT_EQ(printed, "");
  // Nothing was written into the caller's directory either.
  int entries = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(CsdpSolver, SilentUnlessVerbose) {
  test::FdCapture out(STDOUT_FILENO);
  test::FdCapture err(STDERR_FILENO);
  const SdpResult r = solve(contradiction(1.0));  // two CSDP runs
  const std::string printedOut = out.text();
  const std::string printedErr = err.text();
  EXPECT_EQ(r.status, SdpStatus::Infeasible) << r.message;
  EXPECT_EQ(printedOut, "");
  EXPECT_EQ(printedErr, "");
}

TEST(CsdpSolver, VerboseForwardsSolverOutputToStderr) {
  SdpOptions verbose;
  verbose.verbose = true;
  test::FdCapture out(STDOUT_FILENO);
  test::FdCapture err(STDERR_FILENO);
  const SdpResult r = solve(schurProblem(), verbose);
  const std::string printedOut = out.text();
  const std::string printedErr = err.text();
  EXPECT_EQ(r.status, SdpStatus::Optimal) << r.message;
  EXPECT_EQ(printedOut, "");
  EXPECT_NE(printedErr.find("Iter:"), std::string::npos) << printedErr;
}

TEST(CsdpSolver, HasAName) { EXPECT_NE(makeCsdpSolver()->name().find("CSDP"), std::string::npos); }

}  // namespace
}  // namespace obsctl::solver
