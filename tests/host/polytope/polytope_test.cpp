#include <gtest/gtest.h>

#include "../test_specs.hpp"
#include "polytope/polytope.hpp"
#include "spec/input_error.hpp"

namespace obsctl {
namespace {

using test::robotWith;

TEST(Polytope, RobotHasOneVaryingEntryInFAndOneInG) {
  const Polytope p = buildPolytope(parseSpec(test::robotSpecText(), "t.toml"));
  ASSERT_EQ(p.fCoords.size(), 1U);
  ASSERT_EQ(p.gCoords.size(), 1U);
  EXPECT_EQ(p.fCoords[0].label(), "df4/dx3");
  EXPECT_NEAR(p.fCoords[0].lo, -3.33, 1e-12);
  EXPECT_NEAR(p.fCoords[0].hi, 3.33, 1e-12);
  EXPECT_LE(p.fCoords[0].lo, -3.33) << "enclosures round outward";
  EXPECT_GE(p.fCoords[0].hi, 3.33);
  EXPECT_EQ(p.gCoords[0].label(), "dg2/dx2");
  EXPECT_NEAR(p.gCoords[0].lo, -2.0, 1e-12);
  EXPECT_NEAR(p.gCoords[0].hi, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(p.C(0, 0), 1.0) << "dg1/dx1 = 1 folds into C";
  EXPECT_DOUBLE_EQ(p.C(1, 1), 0.0);
  EXPECT_FALSE(p.regional);
  EXPECT_EQ(p.fVertexCount(), 2);
  EXPECT_EQ(p.gVertexCount(), 2);
  EXPECT_DOUBLE_EQ(p.vertexA(1)(3, 2), -19.5 + p.fCoords[0].hi);
  EXPECT_DOUBLE_EQ(p.vertexG(0)(1, 1), p.gCoords[0].lo);
}

TEST(Polytope, LinearEntriesFoldIntoA) {
  const Polytope p = buildPolytope(parseSpec(robotWith("gamma*sin(x3)", "2*x1 - x3"), "t.toml"));
  EXPECT_TRUE(p.fCoords.empty());
  EXPECT_DOUBLE_EQ(p.A(3, 0), 1.95 + 2.0);
  EXPECT_DOUBLE_EQ(p.A(3, 2), -19.5 - 1.0);
  EXPECT_EQ(p.fVertexCount(), 1);
}

TEST(Polytope, VertexCountGrowsAsPowersOfTwo) {
  const Polytope p = buildPolytope(parseSpec(
      robotWith("f = [\"0\", \"0\", \"0\", \"gamma*sin(x3)\"]", "f = [\"0\", \"sin(x1)\", \"tanh(x2)\", \"gamma*sin(x3)\"]"), "t.toml"));
  EXPECT_EQ(p.fCoords.size(), 3U);
  EXPECT_EQ(p.fVertexCount(), 8);
}

// The InputError building the polytope of this spec raises (a test failure when none).
std::string polytopeError(const std::string& specText) {
  try {
    buildPolytope(parseSpec(specText, "t.toml"));
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "the polytope was built";
  return "";
}

TEST(Polytope, UnboundedEntryIsAnErrorNamingIt) {
  const std::string what = polytopeError(robotWith("gamma*sin(x3)", "x3*x3"));
  EXPECT_NE(what.find("df4/dx3"), std::string::npos) << what;
  EXPECT_NE(what.find("plant.f[4]"), std::string::npos) << what;
}

TEST(Polytope, BoxMakesClaimsRegionalAndBoundsFinite) {
  const std::string text = robotWith("gamma*sin(x3)\"]", "x3*x3*x3\"]\nbox = { lo = [-1, -1, -2, -1], hi = [1, 1, 2, 1] }");
  const Polytope q = buildPolytope(parseSpec(text, "t.toml"));
  EXPECT_TRUE(q.regional);
  ASSERT_EQ(q.fCoords.size(), 1U);
  EXPECT_LE(q.fCoords[0].lo, 0.0);
  EXPECT_GE(q.fCoords[0].hi, 12.0);
  EXPECT_LT(q.fCoords[0].hi, 12.0 + 1e-9);
}

TEST(Polytope, NonzeroFAtOriginIsRefused) {
  EXPECT_THROW(buildPolytope(parseSpec(robotWith("gamma*sin(x3)", "cos(x3)"), "t.toml")), InputError);
}

TEST(Polytope, UserBoundTooNarrowIsRefusedWithACounterexample) {
  const std::string text = test::robotSpecText() + "";
  const std::string withBound = robotWith("[design]", "jacobian_bounds = [{ function = \"f\", row = 4, col = 3, lo = -1.0, hi = 1.0 }]\n[design]");
  const std::string what = polytopeError(withBound);
  EXPECT_NE(what.find("jacobian_bounds[1]"), std::string::npos) << what;
  EXPECT_NE(what.find("outside [-1, 1]"), std::string::npos) << what;
}

TEST(Polytope, WiderUserBoundIsUsed) {
  const std::string withBound = robotWith("[design]", "jacobian_bounds = [{ function = \"f\", row = 4, col = 3, lo = -4.0, hi = 5.0 }]\n[design]");
  const Polytope p = buildPolytope(parseSpec(withBound, "t.toml"));
  ASSERT_EQ(p.fCoords.size(), 1U);
  EXPECT_TRUE(p.fCoords[0].userGiven);
  EXPECT_EQ(p.fCoords[0].lo, -4.0);
  EXPECT_EQ(p.fCoords[0].hi, 5.0);
  EXPECT_TRUE(p.warnings.empty());
}

}  // namespace
}  // namespace obsctl
