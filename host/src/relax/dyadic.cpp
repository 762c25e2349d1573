#include "relax/dyadic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace obsctl::relax {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("obsctl::relax: " + what);
}

// Brings two matrices to one exponent (the smaller) without changing their values.
void alignBoth(DyadicMatrix& a, DyadicMatrix& b) {
  const long e = std::min(a.exponent(), b.exponent());
  a.alignTo(e);
  b.alignTo(e);
}

}  // namespace

bool splitDouble(double v, mpz_class& mantissa, long& exponent) {
  if (!std::isfinite(v)) return false;
  if (v == 0.0) {
    mantissa = 0;
    exponent = 0;
    return true;
  }
  int e = 0;
  const double f = std::frexp(v, &e);  // v = f 2^e, |f| in [0.5, 1)
  // 53 bits of f as an integer: exact, since f * 2^53 is an integer below 2^53.
  mantissa = mpz_class(std::ldexp(f, 53));
  exponent = static_cast<long>(e) - 53;
  return true;
}

DyadicMatrix::DyadicMatrix(int rows, int cols) : rows_(rows), cols_(cols) {
  require(rows >= 0 && cols >= 0, "negative matrix dimension");
  data_.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
}

DyadicMatrix DyadicMatrix::fromDouble(const Eigen::MatrixXd& m) {
  DyadicMatrix out(static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  std::vector<long> exps(out.data_.size(), 0);
  long lowest = std::numeric_limits<long>::max();
  for (int r = 0; r < out.rows_; ++r)
    for (int c = 0; c < out.cols_; ++c) {
      long e = 0;
      require(splitDouble(m(r, c), out.at(r, c), e),
              "fromDouble: non-finite entry at (" + std::to_string(r) + "," + std::to_string(c) + ")");
      exps[out.index(r, c)] = e;
      if (sgn(out.at(r, c)) != 0) lowest = std::min(lowest, e);
    }
  if (lowest == std::numeric_limits<long>::max()) return out;  // all zero
  out.exponent_ = lowest;
  for (std::size_t k = 0; k < out.data_.size(); ++k)
    if (sgn(out.data_[k]) != 0) mpz_mul_2exp(out.data_[k].get_mpz_t(), out.data_[k].get_mpz_t(), static_cast<mp_bitcnt_t>(exps[k] - lowest));
  out.normalise();
  return out;
}

DyadicMatrix DyadicMatrix::identity(int n) {
  DyadicMatrix out(n, n);
  for (int i = 0; i < n; ++i) out.at(i, i) = 1;
  return out;
}

DyadicMatrix DyadicMatrix::fromRational(const verify::RationalMatrix& m) {
  DyadicMatrix out(m.rows(), m.cols());
  long denBits = 0;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) {
      const mpz_class& den = m(r, c).get_den();
      require(mpz_popcount(den.get_mpz_t()) == 1, "fromRational: a denominator is not a power of two");
      denBits = std::max(denBits, static_cast<long>(mpz_scan1(den.get_mpz_t(), 0)));
    }
  out.exponent_ = -denBits;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) {
      const long bits = static_cast<long>(mpz_scan1(m(r, c).get_den().get_mpz_t(), 0));
      mpz_mul_2exp(out.at(r, c).get_mpz_t(), m(r, c).get_num().get_mpz_t(), static_cast<mp_bitcnt_t>(denBits - bits));
    }
  out.normalise();
  return out;
}

void DyadicMatrix::alignTo(long e) {
  require(e <= exponent_, "alignTo: exponent can only be lowered");
  if (e == exponent_) return;
  const auto shift = static_cast<mp_bitcnt_t>(exponent_ - e);
  for (auto& v : data_)
    if (sgn(v) != 0) mpz_mul_2exp(v.get_mpz_t(), v.get_mpz_t(), shift);
  exponent_ = e;
}

void DyadicMatrix::normalise() {
  mp_bitcnt_t common = std::numeric_limits<mp_bitcnt_t>::max();
  for (const auto& v : data_)
    if (sgn(v) != 0) common = std::min(common, mpz_scan1(v.get_mpz_t(), 0));
  if (common == std::numeric_limits<mp_bitcnt_t>::max()) {
    exponent_ = 0;
    return;
  }
  if (common == 0) return;
  for (auto& v : data_)
    if (sgn(v) != 0) mpz_tdiv_q_2exp(v.get_mpz_t(), v.get_mpz_t(), common);
  exponent_ += static_cast<long>(common);
}

DyadicMatrix DyadicMatrix::transpose() const {
  DyadicMatrix out(cols_, rows_);
  out.exponent_ = exponent_;
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) out.at(c, r) = data_[index(r, c)];
  return out;
}

DyadicMatrix DyadicMatrix::block(int r0, int c0, int rows, int cols) const {
  require(r0 >= 0 && c0 >= 0 && rows >= 0 && cols >= 0 && r0 + rows <= rows_ && c0 + cols <= cols_, "block: out of range");
  DyadicMatrix out(rows, cols);
  out.exponent_ = exponent_;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) out.at(r, c) = data_[index(r0 + r, c0 + c)];
  return out;
}

void DyadicMatrix::setBlock(int r0, int c0, const DyadicMatrix& b) {
  require(r0 >= 0 && c0 >= 0 && r0 + b.rows_ <= rows_ && c0 + b.cols_ <= cols_, "setBlock: out of range");
  if (b.isZero()) {
    for (int r = 0; r < b.rows_; ++r)
      for (int c = 0; c < b.cols_; ++c) at(r0 + r, c0 + c) = 0;
    return;
  }
  DyadicMatrix src = b;
  if (isZero()) exponent_ = src.exponent_;
  const long e = std::min(exponent_, src.exponent_);
  alignTo(e);
  src.alignTo(e);
  for (int r = 0; r < b.rows_; ++r)
    for (int c = 0; c < b.cols_; ++c) at(r0 + r, c0 + c) = src.at(r, c);
}

bool DyadicMatrix::isSymmetric() const {
  if (rows_ != cols_) return false;
  for (int r = 0; r < rows_; ++r)
    for (int c = r + 1; c < cols_; ++c)
      if (data_[index(r, c)] != data_[index(c, r)]) return false;
  return true;
}

bool DyadicMatrix::isZero() const {
  return std::all_of(data_.begin(), data_.end(), [](const mpz_class& v) { return sgn(v) == 0; });
}

verify::RationalMatrix DyadicMatrix::toRational() const {
  verify::RationalMatrix out(rows_, cols_);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      mpq_class q(data_[index(r, c)]);
      if (exponent_ >= 0)
        mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(exponent_));
      else
        mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-exponent_));
      out(r, c) = q;
    }
  return out;
}

double DyadicMatrix::entryDouble(int r, int c) const {
  long e = 0;
  const double d = mpz_get_d_2exp(&e, data_[index(r, c)].get_mpz_t());
  return std::ldexp(d, static_cast<int>(std::clamp(e + exponent_, -100000L, 100000L)));
}

Eigen::MatrixXd DyadicMatrix::toDouble() const {
  Eigen::MatrixXd out(rows_, cols_);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) out(r, c) = entryDouble(r, c);
  return out;
}

DyadicMatrix operator+(const DyadicMatrix& a0, const DyadicMatrix& b0) {
  require(a0.rows_ == b0.rows_ && a0.cols_ == b0.cols_, "operator+: dimension mismatch");
  if (b0.isZero()) return a0;
  if (a0.isZero()) return b0;
  DyadicMatrix a = a0, b = b0;
  alignBoth(a, b);
  for (std::size_t k = 0; k < a.data_.size(); ++k) a.data_[k] += b.data_[k];
  a.normalise();
  return a;
}

DyadicMatrix operator-(const DyadicMatrix& a, const DyadicMatrix& b) { return a + (-1.0) * b; }

DyadicMatrix operator*(const DyadicMatrix& a, const DyadicMatrix& b) {
  require(a.cols_ == b.rows_, "operator*: dimension mismatch " + std::to_string(a.rows_) + "x" + std::to_string(a.cols_) +
                                  " times " + std::to_string(b.rows_) + "x" + std::to_string(b.cols_));
  DyadicMatrix out(a.rows_, b.cols_);
  out.exponent_ = a.exponent_ + b.exponent_;
  // Column lists of b's nonzeros per row: certificate blocks are mostly structural zeros.
  std::vector<std::vector<int>> nonzero(static_cast<std::size_t>(b.rows_));
  for (int k = 0; k < b.rows_; ++k)
    for (int j = 0; j < b.cols_; ++j)
      if (sgn(b.data_[b.index(k, j)]) != 0) nonzero[static_cast<std::size_t>(k)].push_back(j);
  for (int i = 0; i < a.rows_; ++i)
    for (int k = 0; k < a.cols_; ++k) {
      const mpz_class& aik = a.data_[a.index(i, k)];
      if (sgn(aik) == 0) continue;
      for (int j : nonzero[static_cast<std::size_t>(k)])
        mpz_addmul(out.at(i, j).get_mpz_t(), aik.get_mpz_t(), b.data_[b.index(k, j)].get_mpz_t());
    }
  out.normalise();
  return out;
}

DyadicMatrix operator*(double s, const DyadicMatrix& a) {
  mpz_class m;
  long e = 0;
  require(splitDouble(s, m, e), "operator*: non-finite scalar");
  DyadicMatrix out = a;
  if (sgn(m) == 0) {
    for (auto& v : out.data_) v = 0;
    out.exponent_ = 0;
    return out;
  }
  for (auto& v : out.data_) v *= m;
  out.exponent_ += e;
  out.normalise();
  return out;
}

DyadicMatrix hermitianPart(const DyadicMatrix& x) {
  require(x.rows() == x.cols(), "hermitianPart: matrix is not square");
  return x + x.transpose();
}

}  // namespace obsctl::relax
