// Exact rational linear algebra for certificates: a sign claim about a symmetric matrix
// is proven by an LDL^T in rational arithmetic (GMP), never by a floating eigenvalue.
#pragma once

#include <Eigen/Dense>
#include <gmpxx.h>
#include <vector>

namespace obsctl::verify {

// Dense rational matrix, row-major. Conversions from double are exact.
class RationalMatrix {
 public:
  RationalMatrix() = default;
  RationalMatrix(int rows, int cols);  // zero
  static RationalMatrix fromDouble(const Eigen::MatrixXd& m);
  static RationalMatrix identity(int n);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  mpq_class& operator()(int r, int c) { return data_[static_cast<std::size_t>(r * cols_ + c)]; }
  const mpq_class& operator()(int r, int c) const { return data_[static_cast<std::size_t>(r * cols_ + c)]; }

  RationalMatrix transpose() const;
  RationalMatrix block(int r0, int c0, int rows, int cols) const;
  void setBlock(int r0, int c0, const RationalMatrix& b);
  Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> toLongDouble() const;

  friend RationalMatrix operator+(const RationalMatrix& a, const RationalMatrix& b);
  friend RationalMatrix operator-(const RationalMatrix& a, const RationalMatrix& b);
  friend RationalMatrix operator*(const RationalMatrix& a, const RationalMatrix& b);
  friend RationalMatrix operator*(const mpq_class& s, const RationalMatrix& a);

 private:
  int rows_ = 0;
  int cols_ = 0;
  std::vector<mpq_class> data_;
};

// He(X) = X + X^T.
RationalMatrix hermitianPart(const RationalMatrix& x);

// Sylvester inertia of a symmetric matrix, from an exact LDL^T with symmetric pivoting.
struct Inertia {
  int positive = 0;
  int negative = 0;
  int zero = 0;
};
Inertia inertia(const RationalMatrix& symmetric);
bool isPositiveDefinite(const RationalMatrix& symmetric);

// -He(P Phi) - h Phi^T P Phi - lambda P > 0 exactly (P symmetric, P and Phi square of one
// size, h >= 0): the decay condition of V = z^T P z for z+ = (I + h Phi) z, divided by h, or
// with h = 0 for dz/dt = Phi z. The same answer as isPositiveDefinite of that block, from
// integer products, without the rational matrices in between.
bool decayBlockPositiveDefinite(const RationalMatrix& P, const RationalMatrix& phi, const mpq_class& h,
                                const mpq_class& lambda);

// The same test for one P at many Phi: P's symmetry and integer form are taken once.
class DecayBlocks {
 public:
  explicit DecayBlocks(const RationalMatrix& P);  // throws std::invalid_argument unless square and symmetric
  bool positiveDefinite(const RationalMatrix& phi, const mpq_class& h, const mpq_class& lambda) const;

 private:
  int n_;
  std::vector<mpz_class> pNumerators_;  // P times the lcm of its denominators, row-major
};

// For a claim S < 0: the largest m >= 0, tried from the estimate downward, such that
// -S - m I is proven positive definite exactly; a negative value when even m = 0 fails.
// Used to report the margin that survives verification rather than the solver's.
double provenNegativeMargin(const RationalMatrix& symmetric, double estimate);

// Largest eigenvalue of a symmetric matrix, computed in long double: a report, not a proof.
long double largestEigenvalue(const RationalMatrix& symmetric);

}  // namespace obsctl::verify
