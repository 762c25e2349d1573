// Exact matrices of dyadic rationals (integer * 2^exponent, one exponent per matrix).
// Every double is dyadic, and so is every sum and product of doubles, so the blocks of a
// certificate built from double gains and Lyapunov matrices are exactly representable;
// integer arithmetic on aligned mantissas avoids the gcd that mpq pays on every operation,
// which is what makes exact checks of 100x100 blocks take seconds instead of minutes.
#pragma once

#include <Eigen/Dense>
#include <gmpxx.h>
#include <vector>

#include "verify/exact.hpp"

namespace obsctl::relax {

class DyadicMatrix {
 public:
  DyadicMatrix() = default;
  DyadicMatrix(int rows, int cols);  // zero
  static DyadicMatrix fromDouble(const Eigen::MatrixXd& m);  // exact; throws on non-finite
  static DyadicMatrix identity(int n);
  // Exact when every denominator is a power of two; throws std::invalid_argument otherwise.
  static DyadicMatrix fromRational(const verify::RationalMatrix& m);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  long exponent() const { return exponent_; }
  const mpz_class& mantissa(int r, int c) const { return data_[index(r, c)]; }

  DyadicMatrix transpose() const;
  DyadicMatrix block(int r0, int c0, int rows, int cols) const;
  void setBlock(int r0, int c0, const DyadicMatrix& b);
  bool isSymmetric() const;
  bool isZero() const;

  verify::RationalMatrix toRational() const;
  Eigen::MatrixXd toDouble() const;        // rounded
  double entryDouble(int r, int c) const;  // rounded

  friend DyadicMatrix operator+(const DyadicMatrix& a, const DyadicMatrix& b);
  friend DyadicMatrix operator-(const DyadicMatrix& a, const DyadicMatrix& b);
  friend DyadicMatrix operator*(const DyadicMatrix& a, const DyadicMatrix& b);
  friend DyadicMatrix operator*(double s, const DyadicMatrix& a);  // s must be finite

  // Lowers the exponent to e (<= exponent()), keeping the value.
  void alignTo(long e);
  // Removes common factors of two from the mantissas (the value is unchanged).
  void normalise();

 private:
  std::size_t index(int r, int c) const { return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c); }
  mpz_class& at(int r, int c) { return data_[index(r, c)]; }

  int rows_ = 0;
  int cols_ = 0;
  long exponent_ = 0;
  std::vector<mpz_class> data_;
};

// He(X) = X + X^T.
DyadicMatrix hermitianPart(const DyadicMatrix& x);

// A double as mantissa * 2^exponent (exact); false for non-finite values.
bool splitDouble(double v, mpz_class& mantissa, long& exponent);

}  // namespace obsctl::relax
