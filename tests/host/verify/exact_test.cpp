#include "verify/exact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace obsctl::verify {
namespace {

RationalMatrix fromRows(const std::vector<std::vector<mpq_class>>& rows) {
  RationalMatrix m(static_cast<int>(rows.size()), rows.empty() ? 0 : static_cast<int>(rows[0].size()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) m(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  return m;
}

RationalMatrix diagonal(const std::vector<mpq_class>& d) {
  RationalMatrix m(static_cast<int>(d.size()), static_cast<int>(d.size()));
  for (int i = 0; i < m.rows(); ++i) m(i, i) = d[static_cast<std::size_t>(i)];
  return m;
}

// Q = L U with unit triangular integer factors has det 1, so Q D Q^T is congruent to D
// and its inertia is read off D, whatever the entries grow to.
RationalMatrix unimodular(int n, std::mt19937& rng) {
  std::uniform_int_distribution<int> dist(-3, 3);
  RationalMatrix l = RationalMatrix::identity(n), u = RationalMatrix::identity(n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j) {
      l(i, j) = dist(rng);
      u(j, i) = dist(rng);
    }
  return l * u;
}

void expectInertia(const RationalMatrix& m, int pos, int neg, int zero) {
  const Inertia in = inertia(m);
  EXPECT_EQ(in.positive, pos);
  EXPECT_EQ(in.negative, neg);
  EXPECT_EQ(in.zero, zero);
}

TEST(RationalMatrix, FromDoubleIsExact) {
  Eigen::MatrixXd d(1, 2);
  d << 0.1, -1e-300;
  const RationalMatrix r = RationalMatrix::fromDouble(d);
  EXPECT_EQ(r(0, 0), mpq_class("3602879701896397/36028797018963968"));
  EXPECT_EQ(r(0, 1).get_d(), -1e-300);
  EXPECT_LT(r(0, 1), 0);
}

TEST(RationalMatrix, RejectsNonFinite) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(2, 2);
  d(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RationalMatrix::fromDouble(d), std::invalid_argument);
  d(1, 0) = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(RationalMatrix::fromDouble(d), std::invalid_argument);
}

TEST(RationalMatrix, Arithmetic) {
  const RationalMatrix a = fromRows({{1, 2, 3}, {4, 5, 6}});
  const RationalMatrix b = fromRows({{mpq_class(1, 3), 0}, {0, 1}, {1, -1}});
  const RationalMatrix ab = a * b;
  ASSERT_EQ(ab.rows(), 2);
  ASSERT_EQ(ab.cols(), 2);
  EXPECT_EQ(ab(0, 0), mpq_class(10, 3));
  EXPECT_EQ(ab(0, 1), -1);
  EXPECT_EQ(ab(1, 0), mpq_class(22, 3));
  EXPECT_EQ(ab(1, 1), -1);

  const RationalMatrix at = a.transpose();
  EXPECT_EQ(at.rows(), 3);
  EXPECT_EQ(at(2, 1), 6);
  EXPECT_EQ((a + a)(1, 2), 12);
  EXPECT_EQ((a - a)(1, 2), 0);
  EXPECT_EQ((mpq_class(1, 2) * a)(1, 0), 2);

  const RationalMatrix sq = fromRows({{1, 2}, {5, 7}});
  const RationalMatrix he = hermitianPart(sq);
  EXPECT_EQ(he(0, 0), 2);
  EXPECT_EQ(he(0, 1), 7);
  EXPECT_EQ(he(1, 0), 7);
  EXPECT_EQ(he(1, 1), 14);
}

TEST(RationalMatrix, Blocks) {
  RationalMatrix m(4, 4);
  const RationalMatrix b = fromRows({{1, 2}, {3, 4}});
  m.setBlock(1, 2, b);
  EXPECT_EQ(m(1, 2), 1);
  EXPECT_EQ(m(2, 3), 4);
  EXPECT_EQ(m(0, 0), 0);
  const RationalMatrix back = m.block(1, 2, 2, 2);
  EXPECT_EQ(back(1, 0), 3);
  EXPECT_THROW(m.block(3, 3, 2, 1), std::invalid_argument);
  EXPECT_THROW(m.setBlock(3, 0, b), std::invalid_argument);
  EXPECT_THROW(m.block(-1, 0, 1, 1), std::invalid_argument);
}

TEST(RationalMatrix, DimensionMismatchThrows) {
  const RationalMatrix a(2, 3), b(3, 2);
  EXPECT_THROW(a + b, std::invalid_argument);
  EXPECT_THROW(a - b, std::invalid_argument);
  EXPECT_THROW(a * a, std::invalid_argument);
  EXPECT_NO_THROW(a * b);
  EXPECT_THROW(hermitianPart(a), std::invalid_argument);
  EXPECT_THROW(inertia(a), std::invalid_argument);
}

TEST(RationalMatrix, ToLongDoubleKeepsExtendedPrecision) {
  RationalMatrix m(1, 2);
  m(0, 0) = mpq_class(1, 3);
  m(0, 1) = mpq_class(-2, 7);
  const auto l = m.toLongDouble();
  EXPECT_EQ(l(0, 0), 1.0L / 3.0L);
  EXPECT_EQ(l(0, 1), -2.0L / 7.0L);
}

TEST(Inertia, Diagonal) {
  expectInertia(diagonal({3, -1, 0, mpq_class(1, 7), 0, -5}), 2, 2, 2);
  expectInertia(RationalMatrix::identity(5), 5, 0, 0);
  expectInertia(RationalMatrix(3, 3), 0, 0, 3);
  expectInertia(RationalMatrix(0, 0), 0, 0, 0);
}

TEST(Inertia, ZeroDiagonalNeedsTwoByTwoPivot) {
  expectInertia(fromRows({{0, 1}, {1, 0}}), 1, 1, 0);
  expectInertia(fromRows({{0, 1, 0}, {1, 0, 0}, {0, 0, 0}}), 1, 1, 1);
  // [[0, B], [B^T, 0]] with B of rank 2: eigenvalues are +-sigma_i and one zero.
  RationalMatrix m(5, 5);
  const RationalMatrix b = fromRows({{1, 2, 3}, {2, 4, 7}});
  m.setBlock(0, 2, b);
  m.setBlock(2, 0, b.transpose());
  expectInertia(m, 2, 2, 1);
}

TEST(Inertia, SingularPositiveSemidefinite) {
  // v v^T + w w^T in R^4: rank 2.
  const RationalMatrix v = fromRows({{1}, {2}, {-1}, {3}});
  const RationalMatrix w = fromRows({{0}, {1}, {1}, {mpq_class(1, 2)}});
  const RationalMatrix m = v * v.transpose() + w * w.transpose();
  expectInertia(m, 2, 0, 2);
  EXPECT_FALSE(isPositiveDefinite(m));
}

TEST(Inertia, RandomCongruences) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> sign(-1, 1), magnitude(1, 1000);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 9;
    std::vector<mpq_class> d;
    int pos = 0, neg = 0, zero = 0;
    for (int i = 0; i < n; ++i) {
      const int s = sign(rng);
      (s > 0 ? pos : s < 0 ? neg : zero) += 1;
      d.push_back(mpq_class(s * magnitude(rng), magnitude(rng)));
    }
    const RationalMatrix q = unimodular(n, rng);
    const RationalMatrix m = q * diagonal(d) * q.transpose();
    SCOPED_TRACE(trial);
    expectInertia(m, pos, neg, zero);
    EXPECT_EQ(isPositiveDefinite(m), pos == n);
  }
}

// The definiteness test (fraction-free, on the lcm of the denominators) against the
// inertia of the rational LDL^T, on congruences with denominators that share no factor:
// definite, semidefinite and indefinite, and one eigenvalue a hair from zero either way.
TEST(IsPositiveDefinite, AgreesWithTheInertiaForMixedDenominators) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> sign(-1, 1), magnitude(1, 1000), den(1, 5);
  const int primes[] = {1, 3, 7, 11, 13, 1024};
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 10;
    std::vector<mpq_class> d;
    for (int i = 0; i < n; ++i) {
      const int s = trial % 3 == 0 ? 1 : sign(rng);  // a third are definite
      d.push_back(mpq_class(s * magnitude(rng), primes[den(rng)]));
    }
    if (trial % 5 == 0) d[0] = mpq_class(trial % 2 ? 1 : -1, 1000000007);
    RationalMatrix q = unimodular(n, rng);
    for (int i = 0; i < n; ++i) q(i, i) = mpq_class(1, primes[den(rng)]);  // fractional entries too
    const RationalMatrix m = q * diagonal(d) * q.transpose();
    SCOPED_TRACE(trial);
    EXPECT_EQ(isPositiveDefinite(m), inertia(m).positive == n);
  }
}

// The margin search tries the estimate, then 0, then searches a list on which success is
// monotone: it must return the first success of a plain scan of the same list, 0 when
// only m = 0 holds, and -1 for a matrix that is not negative definite.
TEST(ProvenNegativeMargin, SearchFindsTheFirstSuccessOfTheList) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 24; ++trial) {
    Eigen::MatrixXd g = Eigen::MatrixXd::Zero(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) g(i, j) = u(rng);
    // Every sixth matrix is indefinite (a positive direction added).
    const double shift = trial % 6 == 5 ? -3.0 : 0.01;
    Eigen::MatrixXd sd = -(g * g.transpose() + shift * Eigen::MatrixXd::Identity(6, 6));
    if (trial % 6 == 5) sd(0, 0) = 5.0;
    sd = 0.5 * (sd + sd.transpose()).eval();
    const RationalMatrix s = RationalMatrix::fromDouble(sd);
    const double truth = std::abs(static_cast<double>(largestEigenvalue(s)));
    // Estimates above, at and below the truth, by factors the list's two parts cover, and
    // one far above (1e12 times: only m = 0 holds).
    const int kind = trial % 6;
    const double estimate = truth * (kind == 0 ? 1.0 : kind == 1 ? 1.0 + 1e-9 : kind == 2 ? 37.0 : kind == 3 ? 0.3 : kind == 4 ? 1e12 : 1.0);
    std::vector<double> list{estimate};
    for (int k = 52; k >= 2; k -= 2) list.push_back(estimate * (1.0 - std::ldexp(1.0, -k)));
    for (int k = 1; k <= 30; ++k) list.push_back(std::ldexp(estimate, -k));
    double scanned = isPositiveDefinite(mpq_class(-1) * s) ? 0.0 : -1.0;
    for (double m : list)
      if (isPositiveDefinite(mpq_class(-1) * s - mpq_class(m) * RationalMatrix::identity(6))) {
        scanned = m;
        break;
      }
    if (kind == 4) {
      EXPECT_EQ(scanned, 0.0);
    }
    if (kind == 5) {
      EXPECT_EQ(scanned, -1.0);
    }
    SCOPED_TRACE(trial);
    EXPECT_EQ(provenNegativeMargin(s, estimate), scanned);
  }
}

// The decay block from integer products against the same block built in rationals and
// tested by the rational LDL^T, continuous (h = 0) and discrete, at lambdas either side of
// the largest that holds, with Phi's denominators unlike P's.
TEST(DecayBlockPositiveDefinite, AgreesWithTheBlockBuiltInRationals) {
  using obsctl::verify::decayBlockPositiveDefinite;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int held = 0, failed = 0;
  for (int trial = 0; trial < 16; ++trial) {
    const int n = 2 + trial % 5;
    Eigen::MatrixXd g(n, n), a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        g(i, j) = u(rng);
        a(i, j) = u(rng);
      }
    Eigen::MatrixXd pd = g * g.transpose() + Eigen::MatrixXd::Identity(n, n);
    pd = 0.5 * (pd + pd.transpose()).eval();
    const RationalMatrix P = RationalMatrix::fromDouble(pd);
    // A stable Phi with thirds in it: A - 3 I, divided by 3 exactly.
    RationalMatrix phi = RationalMatrix::fromDouble(a - 3.0 * Eigen::MatrixXd::Identity(n, n));
    phi = mpq_class(1, 3) * phi;
    const mpq_class h = trial % 2 ? mpq_class(1, 1000) : mpq_class(0);
    for (const mpq_class& lambda : {mpq_class(0), mpq_class(1, 2), mpq_class(2), mpq_class(5)}) {
      const RationalMatrix pphi = P * phi;
      const RationalMatrix block =
          RationalMatrix(n, n) - hermitianPart(pphi) - h * (phi.transpose() * pphi) - lambda * P;
      const bool rational = inertia(block).positive == n;
      SCOPED_TRACE(trial);
      EXPECT_EQ(decayBlockPositiveDefinite(P, phi, h, lambda), rational);
      (rational ? held : failed) += 1;
    }
  }
  EXPECT_GT(held, 0);  // both answers occur
  EXPECT_GT(failed, 0);
}

TEST(Inertia, NonSymmetricThrows) {
  const RationalMatrix m = fromRows({{1, 2}, {mpq_class(2) + mpq_class(1, 1000000), 1}});
  EXPECT_THROW(inertia(m), std::invalid_argument);
  EXPECT_THROW(isPositiveDefinite(m), std::invalid_argument);
  EXPECT_THROW(provenNegativeMargin(m, 1.0), std::invalid_argument);
  EXPECT_THROW(largestEigenvalue(m), std::invalid_argument);
  EXPECT_THROW(inertia(RationalMatrix(2, 3)), std::invalid_argument);
}

// [[F(k+1), F(k)], [F(k), F(k-1)]] has determinant (-1)^k (Cassini) and integer entries
// below 2^53, so it is exactly a double matrix. Its small eigenvalue is +-1/F(k+2)
// ~ 1e-16 while floating error is eps * F(k+2) ~ 1, so the floating sign is noise and
// only exact arithmetic can tell positive definite (k even) from indefinite (k odd).
TEST(Inertia, ExactWhereFloatingSignIsWrong) {
  std::vector<std::int64_t> fib{0, 1};
  while (fib.size() < 79) fib.push_back(fib[fib.size() - 1] + fib[fib.size() - 2]);
  ASSERT_LT(fib[78], std::int64_t{1} << 53);

  int floatingWrong = 0;
  for (int k = 60; k <= 77; ++k) {
    Eigen::MatrixXd a(2, 2);
    a << static_cast<double>(fib[static_cast<std::size_t>(k + 1)]),
        static_cast<double>(fib[static_cast<std::size_t>(k)]),
        static_cast<double>(fib[static_cast<std::size_t>(k)]),
        static_cast<double>(fib[static_cast<std::size_t>(k - 1)]);
    const RationalMatrix r = RationalMatrix::fromDouble(a);
    ASSERT_EQ(r(0, 0) * r(1, 1) - r(0, 1) * r(1, 0), k % 2 == 0 ? 1 : -1);
    SCOPED_TRACE(k);
    if (k % 2 == 0) {
      expectInertia(r, 2, 0, 0);
      EXPECT_TRUE(isPositiveDefinite(r));
      // The negated matrix is exactly negative definite: m = 0 is provable, whatever
      // the floating estimate says.
      const RationalMatrix s = mpq_class(-1) * r;
      EXPECT_EQ(provenNegativeMargin(s, 0.0), 0.0);
      const double est = -static_cast<double>(largestEigenvalue(s));
      const double margin = provenNegativeMargin(s, est);
      EXPECT_GE(margin, 0.0);
      EXPECT_TRUE(isPositiveDefinite(mpq_class(-1) * s - mpq_class(margin) * RationalMatrix::identity(2)));
    } else {
      expectInertia(r, 1, 1, 0);
      EXPECT_FALSE(isPositiveDefinite(r));
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
    const double lambdaMin = es.eigenvalues()(0);
    if ((k % 2 == 0) != (lambdaMin > 0.0)) ++floatingWrong;
  }
  // The point of the module: double precision misjudges at least one of these.
  EXPECT_GT(floatingWrong, 0);
}

// [[1, 1], [1, 1 + 2^-52]] is positive definite exactly (det 2^-52).
TEST(Inertia, OneUlpFromSingular) {
  Eigen::MatrixXd a(2, 2);
  a << 1.0, 1.0, 1.0, 1.0 + std::ldexp(1.0, -52);
  EXPECT_TRUE(isPositiveDefinite(RationalMatrix::fromDouble(a)));
  a(1, 1) = 1.0;
  expectInertia(RationalMatrix::fromDouble(a), 1, 0, 1);
}

TEST(ProvenNegativeMargin, DiagonalMarginIsExactlyProvable) {
  const RationalMatrix s = diagonal({-1, -2, -3});
  const RationalMatrix minusS = mpq_class(-1) * s;
  const RationalMatrix id = RationalMatrix::identity(3);

  // m = 1 makes -S - m I singular, so the estimate itself must be rejected.
  const double m1 = provenNegativeMargin(s, 1.0);
  EXPECT_LT(m1, 1.0);
  EXPECT_GT(m1, 1.0 - 1e-15);
  EXPECT_TRUE(isPositiveDefinite(minusS - mpq_class(m1) * id));

  // An underestimate is proven as is.
  EXPECT_EQ(provenNegativeMargin(s, 0.5), 0.5);

  // A wild overestimate falls back along the list, still proven and below the truth.
  const double m10 = provenNegativeMargin(s, 10.0);
  EXPECT_GT(m10, 0.5);
  EXPECT_LT(m10, 1.0);
  EXPECT_TRUE(isPositiveDefinite(minusS - mpq_class(m10) * id));

  // Non-positive estimates only ask whether S < 0 at all.
  EXPECT_EQ(provenNegativeMargin(s, 0.0), 0.0);
  EXPECT_EQ(provenNegativeMargin(s, -3.0), 0.0);
  EXPECT_THROW(provenNegativeMargin(s, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(ProvenNegativeMargin, NotNegativeDefinite) {
  EXPECT_LT(provenNegativeMargin(diagonal({-1, 0, -2}), 1.0), 0.0);
  EXPECT_LT(provenNegativeMargin(diagonal({-1, mpq_class(1, 1000000), -2}), 1.0), 0.0);
  EXPECT_LT(provenNegativeMargin(fromRows({{0, 1}, {1, 0}}), 1.0), 0.0);
  EXPECT_LT(provenNegativeMargin(RationalMatrix(3, 3), 0.0), 0.0);
}

TEST(ProvenNegativeMargin, DenseMatchesFloatingEigenvalue) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd g(8, 8);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) g(i, j) = u(rng);
  // S = -(G G^T + I/4), rounded to double and then taken exactly: symmetric, and
  // negative definite with a margin of about 1/4 or more.
  Eigen::MatrixXd sd = -(g * g.transpose() + 0.25 * Eigen::MatrixXd::Identity(8, 8));
  sd = 0.5 * (sd + sd.transpose()).eval();
  const RationalMatrix s = RationalMatrix::fromDouble(sd);
  const long double lambdaMax = largestEigenvalue(s);
  ASSERT_LT(lambdaMax, -0.2L);
  const double est = -static_cast<double>(lambdaMax);
  const double m = provenNegativeMargin(s, est);
  EXPECT_LE(m, est);
  EXPECT_GT(m, est * (1.0 - 1e-12));
  EXPECT_TRUE(isPositiveDefinite(mpq_class(-1) * s - mpq_class(m) * RationalMatrix::identity(8)));
  // A little above the true margin is not provable: the search did not cheat.
  EXPECT_FALSE(isPositiveDefinite(mpq_class(-1) * s - mpq_class(est * (1.0 + 1e-12)) * RationalMatrix::identity(8)));
}

TEST(LargestEigenvalue, KnownSpectrum) {
  // Q diag(-4, 1, 2.5) Q^T with Q = rotation by a Pythagorean angle (3/5, 4/5), exact.
  const RationalMatrix q = fromRows({{mpq_class(3, 5), mpq_class(-4, 5), 0},
                                     {mpq_class(4, 5), mpq_class(3, 5), 0},
                                     {0, 0, 1}});
  const RationalMatrix m = q * diagonal({-4, 1, mpq_class(5, 2)}) * q.transpose();
  EXPECT_NEAR(static_cast<double>(largestEigenvalue(m)), 2.5, 1e-15);
  EXPECT_THROW(largestEigenvalue(RationalMatrix(0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace obsctl::verify
