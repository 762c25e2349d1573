#include "relax/pd_proof.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace obsctl::relax {
namespace {

using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

// Power of two near 1/sqrt(v): scalings by powers of two are exact.
double inverseRootScale(double v) { return std::exp2(-std::round(0.5 * std::log2(v))); }

// X with X S X^T close to diagonal, from a floating LDL^T of the equilibrated S. X is
// (unit lower triangular) * (permutation) * (positive powers-of-two diagonal) exactly,
// whatever the rounding, so it is nonsingular. Empty when the floating factorisation
// already says S is not positive definite.
Eigen::MatrixXd congruence(const Eigen::MatrixXd& s) {
  const Eigen::Index n = s.rows();
  Eigen::VectorXd sigma(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(s(i, i) > 0.0) || !std::isfinite(s(i, i))) return {};
    sigma(i) = inverseRootScale(s(i, i));
  }
  MatrixL se(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      se(i, j) = static_cast<long double>(s(i, j)) * static_cast<long double>(sigma(i)) * static_cast<long double>(sigma(j));
  const Eigen::LDLT<MatrixL> ldlt(se);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0L).all()) return {};
  // se = P^T L D L^T P, so L^-1 P se P^T L^-T = D.
  MatrixL linv = MatrixL::Identity(n, n);
  ldlt.matrixL().solveInPlace(linv);
  Eigen::MatrixXd l = linv.cast<double>();
  for (Eigen::Index i = 0; i < n; ++i) {
    l(i, i) = 1.0;
    for (Eigen::Index j = i + 1; j < n; ++j) l(i, j) = 0.0;
  }
  if (!l.allFinite()) return {};
  Eigen::PermutationMatrix<Eigen::Dynamic> perm(ldlt.transpositionsP());
  const Eigen::MatrixXd pm = perm * Eigen::MatrixXd::Identity(n, n);
  return (l * pm) * sigma.asDiagonal();
}

// Exact: is T strictly diagonally dominant after the positive diagonal scaling w (powers of
// two, from T's own diagonal)? Then T > 0 (Gershgorin).
bool scaledDominant(const DyadicMatrix& t) {
  const int n = t.rows();
  std::vector<long> shift(static_cast<std::size_t>(n));
  Eigen::MatrixXd approx = t.toDouble();
  for (int i = 0; i < n; ++i) {
    if (sgn(t.mantissa(i, i)) <= 0) return false;
    shift[static_cast<std::size_t>(i)] = static_cast<long>(std::round(-0.5 * std::log2(approx(i, i))));
  }
  // Quick floating look first: most failures are clear failures.
  for (int i = 0; i < n; ++i) {
    double off = 0.0;
    for (int j = 0; j < n; ++j)
      if (j != i) off += std::ldexp(std::abs(approx(i, j)), static_cast<int>(shift[static_cast<std::size_t>(j)]));
    if (!(std::ldexp(approx(i, i), static_cast<int>(shift[static_cast<std::size_t>(i)])) > off * (1.0 - 1e-6))) return false;
  }
  const long lowest = *std::min_element(shift.begin(), shift.end());
  mpz_class lhs, rhs, term;
  for (int i = 0; i < n; ++i) {
    mpz_mul_2exp(lhs.get_mpz_t(), t.mantissa(i, i).get_mpz_t(), static_cast<mp_bitcnt_t>(shift[static_cast<std::size_t>(i)] - lowest));
    rhs = 0;
    for (int j = 0; j < n; ++j) {
      if (j == i || sgn(t.mantissa(i, j)) == 0) continue;
      mpz_abs(term.get_mpz_t(), t.mantissa(i, j).get_mpz_t());
      mpz_mul_2exp(term.get_mpz_t(), term.get_mpz_t(), static_cast<mp_bitcnt_t>(shift[static_cast<std::size_t>(j)] - lowest));
      rhs += term;
    }
    if (!(lhs > rhs)) return false;
  }
  return true;
}

// v^T S v <= 0 exactly for S's floating eigenvector of the smallest eigenvalue: a proof
// that S is not positive definite.
bool refuted(const DyadicMatrix& s) {
  for (int i = 0; i < s.rows(); ++i)
    if (sgn(s.mantissa(i, i)) <= 0) return true;
  const Eigen::MatrixXd sd = s.toDouble();
  if (!sd.allFinite()) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (sd + sd.transpose()));
  if (eig.info() != Eigen::Success || eig.eigenvalues()(0) > 0.0) return false;
  const DyadicMatrix v = DyadicMatrix::fromDouble(eig.eigenvectors().col(0));
  const DyadicMatrix q = v.transpose() * s * v;
  return sgn(q.mantissa(0, 0)) <= 0;
}

// Proves T > 0 by up to `passes` congruences, each of which squares the relative
// accuracy of the near-diagonal form.
bool provenByCongruence(const DyadicMatrix& t, int passes) {
  DyadicMatrix current = t;
  for (int pass = 0; pass < passes; ++pass) {
    const Eigen::MatrixXd x = congruence(current.toDouble());
    if (x.size() == 0) return false;
    const DyadicMatrix X = DyadicMatrix::fromDouble(x);
    current = X * current * X.transpose();
    if (scaledDominant(current)) return true;
  }
  return false;
}

}  // namespace

// Each candidate is proven on its own shifted matrix S - m J (a Gershgorin bound on one
// shared form would lose a factor of up to sqrt(n)); so the candidates are few: just below
// the floating estimate, half of it, the caller's threshold, and 0.
MarginProof provePositiveMargin(const DyadicMatrix& S, const DyadicMatrix& J0, double estimate, double required) {
  if (!S.isSymmetric()) throw std::invalid_argument("obsctl::relax: provePositiveMargin: matrix is not exactly symmetric");
  const DyadicMatrix J = J0.rows() == 0 ? DyadicMatrix::identity(S.rows()) : J0;
  if (J.rows() != S.rows() || !J.isSymmetric()) throw std::invalid_argument("obsctl::relax: provePositiveMargin: bad shift matrix");
  MarginProof out;
  if (S.rows() == 0) {
    out.margin = 0.0;
    return out;
  }
  std::vector<double> tries;
  if (std::isfinite(estimate) && estimate > 0.0) {
    for (double m : {estimate * (1.0 - std::ldexp(1.0, -10)), 0.5 * estimate})
      if (m > required) tries.push_back(m);
  }
  if (std::isfinite(required) && required > 0.0) tries.push_back(required);
  tries.push_back(0.0);
  for (double m : tries)
    if (provenByCongruence(m == 0.0 ? S : S - m * J, m == 0.0 ? 3 : 2)) {
      out.margin = m;
      return out;
    }
  if (refuted(S)) return out;
  out.exactFallback = true;
  if (!verify::isPositiveDefinite(S.toRational())) return out;
  out.margin = 0.0;
  if (std::isfinite(required) && required > 0.0 && verify::isPositiveDefinite((S - required * J).toRational()))
    out.margin = required;
  return out;
}

bool provePositiveDefinite(const DyadicMatrix& S) { return provePositiveMargin(S, DyadicMatrix(), 0.0, 0.0).margin >= 0.0; }

}  // namespace obsctl::relax
