#include "verify/exact.hpp"

#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>

namespace obsctl::verify {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("obsctl::verify: " + what);
}

void requireSameShape(const RationalMatrix& a, const RationalMatrix& b, const char* op) {
  require(a.rows() == b.rows() && a.cols() == b.cols(),
          std::string(op) + ": dimension mismatch " + std::to_string(a.rows()) + "x" +
              std::to_string(a.cols()) + " vs " + std::to_string(b.rows()) + "x" +
              std::to_string(b.cols()));
}

void requireSymmetric(const RationalMatrix& s, const char* who) {
  require(s.rows() == s.cols(), std::string(who) + ": matrix is not square");
  for (int i = 0; i < s.rows(); ++i)
    for (int j = i + 1; j < s.cols(); ++j)
      require(s(i, j) == s(j, i), std::string(who) + ": matrix is not exactly symmetric at (" +
                                      std::to_string(i) + "," + std::to_string(j) + ")");
}

// Bit size of a rational: the pivot with the shortest numbers keeps the Schur
// complements short too (their entries are ratios of minors that contain the pivot).
std::size_t bitSize(const mpq_class& q) {
  return mpz_sizeinbase(q.get_num_mpz_t(), 2) + mpz_sizeinbase(q.get_den_mpz_t(), 2);
}

// Symmetric elimination on the upper triangle only (at(i,j) with i <= j). Each step
// removes a 1x1 pivot (a nonzero diagonal entry) or, when every remaining diagonal
// entry is zero, a 2x2 pivot [[0,b],[b,0]] that contributes one positive and one
// negative eigenvalue. This is P A P^T = L D L^T with block-diagonal D, so by
// Sylvester's law the inertia of A is that of D. mpq arithmetic keeps every entry in
// lowest terms, which is what bounds the growth. (A definiteness test needs no inertia:
// positiveDefinite below.)
class Ldlt {
 public:
  explicit Ldlt(const RationalMatrix& s) : n_(s.rows()), w_(static_cast<std::size_t>(n_) * n_) {
    for (int i = 0; i < n_; ++i)
      for (int j = i; j < n_; ++j) at(i, j) = s(i, j);
    for (int i = 0; i < n_; ++i) active_.push_back(i);
  }

  Inertia run() {
    Inertia in;
    while (!active_.empty()) {
      int p = -1;
      std::size_t best = 0;
      for (int i : active_) {
        const int s = sgn(at(i, i));
        if (s != 0 && (p < 0 || bitSize(at(i, i)) < best)) {
          p = i;
          best = bitSize(at(i, i));
        }
      }
      if (p >= 0) {
        (sgn(at(p, p)) > 0 ? in.positive : in.negative) += 1;
        eliminate1(p);
        continue;
      }
      int q = -1;
      for (std::size_t a = 0; a < active_.size(); ++a)
        for (std::size_t b = a + 1; b < active_.size(); ++b) {
          const mpq_class& v = at(active_[a], active_[b]);
          if (sgn(v) != 0 && (p < 0 || bitSize(v) < best)) {
            p = active_[a];
            q = active_[b];
            best = bitSize(v);
          }
        }
      if (p < 0) {  // the whole remaining Schur complement is zero
        in.zero += static_cast<int>(active_.size());
        break;
      }
      in.positive += 1;
      in.negative += 1;
      eliminate2(p, q);
    }
    return in;
  }

 private:
  mpq_class& at(int i, int j) {
    return i <= j ? w_[static_cast<std::size_t>(i) * n_ + j] : w_[static_cast<std::size_t>(j) * n_ + i];
  }

  void deactivate(int p) {
    for (std::size_t k = 0; k < active_.size(); ++k)
      if (active_[k] == p) {
        active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(k));
        return;
      }
  }

  // A_ij -= A_ip A_pj / A_pp for the remaining i <= j; zero couplings are skipped,
  // which matters for LMI blocks (identity and zero blocks).
  void eliminate1(int p) {
    deactivate(p);
    const mpq_class d = at(p, p);
    mpq_class l, t;
    for (std::size_t a = 0; a < active_.size(); ++a) {
      const int i = active_[a];
      if (sgn(at(i, p)) == 0) continue;
      l = at(i, p) / d;
      for (std::size_t b = a; b < active_.size(); ++b) {
        const int j = active_[b];
        if (sgn(at(p, j)) == 0) continue;
        t = l * at(p, j);
        at(i, j) -= t;
      }
    }
  }

  // The pivot block is E = [[0,b],[b,0]], E^-1 = [[0,1],[1,0]]/b, so the update is
  // A_ij -= (A_ip A_qj + A_iq A_pj) / b.
  void eliminate2(int p, int q) {
    deactivate(p);
    deactivate(q);
    const mpq_class b = at(p, q);
    mpq_class lp, lq, t;
    for (std::size_t x = 0; x < active_.size(); ++x) {
      const int i = active_[x];
      const bool hasP = sgn(at(i, p)) != 0, hasQ = sgn(at(i, q)) != 0;
      if (!hasP && !hasQ) continue;
      lp = at(i, p) / b;  // multiplies row q
      lq = at(i, q) / b;  // multiplies row p
      for (std::size_t y = x; y < active_.size(); ++y) {
        const int j = active_[y];
        if (hasP && sgn(at(q, j)) != 0) {
          t = lp * at(q, j);
          at(i, j) -= t;
        }
        if (hasQ && sgn(at(p, j)) != 0) {
          t = lq * at(p, j);
          at(i, j) -= t;
        }
      }
    }
  }

  int n_;
  std::vector<mpq_class> w_;
  std::vector<int> active_;
};

// mpq -> long double rounded to within about one ulp: mpq_get_d alone would throw away
// the 11 extra bits that are the reason for computing the report in long double.
long double toLongDoubleValue(const mpq_class& q) {
  mpf_t f, head;
  mpf_init2(f, 192);
  mpf_init2(head, 192);
  mpf_set_q(f, q.get_mpq_t());
  long e1 = 0, e2 = 0;
  const double d1 = mpf_get_d_2exp(&e1, f);  // truncated to 53 bits, |d1| in [0.5, 1)
  mpf_set_d(head, d1);
  if (e1 >= 0)
    mpf_mul_2exp(head, head, static_cast<mp_bitcnt_t>(e1));
  else
    mpf_div_2exp(head, head, static_cast<mp_bitcnt_t>(-e1));
  mpf_sub(f, f, head);
  const double d2 = mpf_get_d_2exp(&e2, f);
  mpf_clear(head);
  mpf_clear(f);
  return std::ldexp(static_cast<long double>(d1), static_cast<int>(e1)) +
         std::ldexp(static_cast<long double>(d2), static_cast<int>(e2));
}

// Sylvester's criterion, fraction-free: an integer symmetric matrix (row-major, n x n, the
// upper triangle read and overwritten) is positive definite exactly when its leading
// principal minors are positive, and Bareiss's elimination produces those minors as its
// pivots with exact integer divisions, no gcd per operation (what the rational LDL^T pays).
bool integerPositiveDefinite(std::vector<mpz_class>& a, int n) {
  const auto at = [n](int i, int j) { return static_cast<std::size_t>(i) * static_cast<std::size_t>(n) + static_cast<std::size_t>(j); };
  mpz_class previous = 1, t, u;
  for (int k = 0; k < n; ++k) {
    const mpz_class& pivot = a[at(k, k)];
    if (sgn(pivot) <= 0) return false;
    for (int i = k + 1; i < n; ++i) {
      const mpz_class& ki = a[at(k, i)];
      for (int j = i; j < n; ++j) {
        mpz_class& e = a[at(i, j)];
        mpz_mul(t.get_mpz_t(), pivot.get_mpz_t(), e.get_mpz_t());
        mpz_mul(u.get_mpz_t(), ki.get_mpz_t(), a[at(k, j)].get_mpz_t());
        mpz_sub(t.get_mpz_t(), t.get_mpz_t(), u.get_mpz_t());
        mpz_divexact(e.get_mpz_t(), t.get_mpz_t(), previous.get_mpz_t());
      }
    }
    previous = pivot;
  }
  return true;
}

// m = integers / denominator, the denominator the lcm of m's: the form in which sums and
// products need no gcd until a result is put in lowest terms once (if ever).
struct IntegerForm {
  mpz_class denominator = 1;
  std::vector<mpz_class> numerators;  // row-major
};

IntegerForm integerForm(const RationalMatrix& m) {
  IntegerForm f;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j)
      if (sgn(m(i, j)) != 0) mpz_lcm(f.denominator.get_mpz_t(), f.denominator.get_mpz_t(), m(i, j).get_den_mpz_t());
  f.numerators.resize(static_cast<std::size_t>(m.rows()) * static_cast<std::size_t>(m.cols()));
  mpz_class t;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) {
      const mpq_class& q = m(i, j);
      if (sgn(q) == 0) continue;
      mpz_divexact(t.get_mpz_t(), f.denominator.get_mpz_t(), q.get_den_mpz_t());
      mpz_mul(f.numerators[static_cast<std::size_t>(i * m.cols() + j)].get_mpz_t(), q.get_num_mpz_t(), t.get_mpz_t());
    }
  return f;
}

// Integer product of two integer forms' numerators (rows x inner times inner x cols).
std::vector<mpz_class> integerProduct(const std::vector<mpz_class>& a, const std::vector<mpz_class>& b, int rows, int inner,
                                      int cols) {
  std::vector<mpz_class> r(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int i = 0; i < rows; ++i)
    for (int k = 0; k < inner; ++k) {
      const mpz_class& x = a[static_cast<std::size_t>(i * inner + k)];
      if (sgn(x) == 0) continue;  // LMI blocks are mostly structural zeros
      for (int j = 0; j < cols; ++j) {
        const mpz_class& y = b[static_cast<std::size_t>(k * cols + j)];
        if (sgn(y) != 0) mpz_addmul(r[static_cast<std::size_t>(i * cols + j)].get_mpz_t(), x.get_mpz_t(), y.get_mpz_t());
      }
    }
  return r;
}

// A symmetric S > 0, upper triangle read: the integer test on D S, D > 0 the lcm of the
// denominators.
bool positiveDefinite(const RationalMatrix& s) {
  const IntegerForm f = integerForm(s);
  std::vector<mpz_class> a = f.numerators;
  return integerPositiveDefinite(a, s.rows());
}

}  // namespace

RationalMatrix::RationalMatrix(int rows, int cols) : rows_(rows), cols_(cols) {
  require(rows >= 0 && cols >= 0, "negative matrix dimension");
  data_.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
}

RationalMatrix RationalMatrix::fromDouble(const Eigen::MatrixXd& m) {
  RationalMatrix r(static_cast<int>(m.rows()), static_cast<int>(m.cols()));
  for (int i = 0; i < r.rows(); ++i)
    for (int j = 0; j < r.cols(); ++j) {
      const double v = m(i, j);
      require(std::isfinite(v), "fromDouble: non-finite entry at (" + std::to_string(i) + "," +
                                    std::to_string(j) + ")");
      r(i, j) = mpq_class(v);
    }
  return r;
}

RationalMatrix RationalMatrix::identity(int n) {
  RationalMatrix r(n, n);
  for (int i = 0; i < n; ++i) r(i, i) = 1;
  return r;
}

RationalMatrix RationalMatrix::transpose() const {
  RationalMatrix r(cols_, rows_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) r(j, i) = (*this)(i, j);
  return r;
}

RationalMatrix RationalMatrix::block(int r0, int c0, int rows, int cols) const {
  require(r0 >= 0 && c0 >= 0 && rows >= 0 && cols >= 0 && r0 + rows <= rows_ && c0 + cols <= cols_,
          "block: out of range");
  RationalMatrix r(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) r(i, j) = (*this)(r0 + i, c0 + j);
  return r;
}

void RationalMatrix::setBlock(int r0, int c0, const RationalMatrix& b) {
  require(r0 >= 0 && c0 >= 0 && r0 + b.rows() <= rows_ && c0 + b.cols() <= cols_,
          "setBlock: out of range");
  for (int i = 0; i < b.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j) (*this)(r0 + i, c0 + j) = b(i, j);
}

Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> RationalMatrix::toLongDouble() const {
  Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic> r(rows_, cols_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) r(i, j) = toLongDoubleValue((*this)(i, j));
  return r;
}

RationalMatrix operator+(const RationalMatrix& a, const RationalMatrix& b) {
  requireSameShape(a, b, "operator+");
  RationalMatrix r(a.rows(), a.cols());
  for (std::size_t k = 0; k < a.data_.size(); ++k) r.data_[k] = a.data_[k] + b.data_[k];
  return r;
}

RationalMatrix operator-(const RationalMatrix& a, const RationalMatrix& b) {
  requireSameShape(a, b, "operator-");
  RationalMatrix r(a.rows(), a.cols());
  for (std::size_t k = 0; k < a.data_.size(); ++k) r.data_[k] = a.data_[k] - b.data_[k];
  return r;
}

RationalMatrix operator*(const RationalMatrix& a, const RationalMatrix& b) {
  require(a.cols() == b.rows(), "operator*: dimension mismatch " + std::to_string(a.rows()) + "x" +
                                    std::to_string(a.cols()) + " times " +
                                    std::to_string(b.rows()) + "x" + std::to_string(b.cols()));
  const IntegerForm fa = integerForm(a), fb = integerForm(b);
  const mpz_class denominator = fa.denominator * fb.denominator;
  std::vector<mpz_class> p = integerProduct(fa.numerators, fb.numerators, a.rows(), a.cols(), b.cols());
  RationalMatrix r(a.rows(), b.cols());
  for (int i = 0; i < a.rows(); ++i)
    for (int j = 0; j < b.cols(); ++j) {
      mpq_class& e = r(i, j);
      mpz_swap(mpq_numref(e.get_mpq_t()), p[static_cast<std::size_t>(i * b.cols() + j)].get_mpz_t());
      mpz_set(mpq_denref(e.get_mpq_t()), denominator.get_mpz_t());
      e.canonicalize();
    }
  return r;
}

RationalMatrix operator*(const mpq_class& s, const RationalMatrix& a) {
  RationalMatrix r(a.rows(), a.cols());
  for (std::size_t k = 0; k < a.data_.size(); ++k) r.data_[k] = s * a.data_[k];
  return r;
}

RationalMatrix hermitianPart(const RationalMatrix& x) {
  require(x.rows() == x.cols(), "hermitianPart: matrix is not square");
  return x + x.transpose();
}

Inertia inertia(const RationalMatrix& symmetric) {
  requireSymmetric(symmetric, "inertia");
  return Ldlt(symmetric).run();
}

bool isPositiveDefinite(const RationalMatrix& symmetric) {
  requireSymmetric(symmetric, "isPositiveDefinite");
  return positiveDefinite(symmetric);
}

DecayBlocks::DecayBlocks(const RationalMatrix& P) : n_(P.rows()) {
  require(P.cols() == n_, "decayBlockPositiveDefinite: P must be square");
  requireSymmetric(P, "decayBlockPositiveDefinite");
  pNumerators_ = integerForm(P).numerators;
}

bool DecayBlocks::positiveDefinite(const RationalMatrix& phi, const mpq_class& h, const mpq_class& lambda) const {
  const int n = n_;
  require(phi.rows() == n && phi.cols() == n, "decayBlockPositiveDefinite: P and Phi must be square, of one size");
  require(sgn(h) >= 0, "decayBlockPositiveDefinite: negative h");
  // With P = Pi / p, Phi = Fi / f, h = hn / hd, lambda = ln / ld, the block times
  // s = p f^2 hd ld > 0 is the integer matrix
  //   -(Pi Fi + Fi^T Pi) f hd ld - hn ld Fi^T Pi Fi - ln hd f^2 Pi,
  // positive definite exactly when the block is.
  const IntegerForm ff = integerForm(phi);
  std::vector<mpz_class> fiT(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) fiT[static_cast<std::size_t>(j * n + i)] = ff.numerators[static_cast<std::size_t>(i * n + j)];
  const std::vector<mpz_class> pf = integerProduct(pNumerators_, ff.numerators, n, n, n);
  const std::vector<mpz_class> fpf = integerProduct(fiT, pf, n, n, n);
  const mpz_class& f = ff.denominator;
  const mpz_class cHe = f * h.get_den() * lambda.get_den();
  const mpz_class cQuad = h.get_num() * lambda.get_den();
  const mpz_class cP = lambda.get_num() * h.get_den() * f * f;
  std::vector<mpz_class> a(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  mpz_class he;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {
      const auto ij = static_cast<std::size_t>(i * n + j), ji = static_cast<std::size_t>(j * n + i);
      mpz_class& e = a[ij];
      he = pf[ij] + pf[ji];  // (Pi Fi)_ij + (Fi^T Pi)_ij, Pi symmetric
      mpz_mul(e.get_mpz_t(), he.get_mpz_t(), cHe.get_mpz_t());
      mpz_addmul(e.get_mpz_t(), fpf[ij].get_mpz_t(), cQuad.get_mpz_t());
      mpz_addmul(e.get_mpz_t(), pNumerators_[ij].get_mpz_t(), cP.get_mpz_t());
      mpz_neg(e.get_mpz_t(), e.get_mpz_t());
    }
  return integerPositiveDefinite(a, n);
}

bool decayBlockPositiveDefinite(const RationalMatrix& P, const RationalMatrix& phi, const mpq_class& h,
                                const mpq_class& lambda) {
  return DecayBlocks(P).positiveDefinite(phi, h, lambda);
}

// The search. -S - m I is positive definite exactly when m < lambda_min(-S), so success
// is monotone in m and the first success in a decreasing list is the largest proven
// candidate. The list, in decreasing order, is
//   estimate,
//   estimate * (1 - 2^-k) for k = 52, 50, ..., 2    (the estimate was slightly optimistic,
//                                                   e.g. rounding in the solver or in the
//                                                   floating eigenvalue),
//   estimate * 2^-k       for k = 1, 2, ..., 30     (it was off by a factor),
// then 0.
// Each candidate is the double actually computed and is converted exactly, so the
// returned double is itself a proven margin (-S - m I > 0 for exactly that m), never
// larger than the estimate.
// The estimate itself is tried first, since it usually holds (one factorization); then
// m = 0, so that an invalid certificate costs two; then the first success is found by a
// doubling search and a bisection (monotone success: the same candidate as a scan).
// m = 0 needs no factorization of its own once any m > 0 succeeds: -S - m I > 0 with
// m > 0 implies -S > 0.
double provenNegativeMargin(const RationalMatrix& symmetric, double estimate) {
  requireSymmetric(symmetric, "provenNegativeMargin");
  require(std::isfinite(estimate), "provenNegativeMargin: non-finite estimate");
  const RationalMatrix negated = mpq_class(-1) * symmetric;
  if (!(estimate > 0.0)) return positiveDefinite(negated) ? 0.0 : -1.0;

  std::vector<double> list{estimate};
  for (int k = 52; k >= 2; k -= 2) list.push_back(estimate * (1.0 - std::ldexp(1.0, -k)));
  for (int k = 1; k <= 30; ++k) list.push_back(std::ldexp(estimate, -k));
  std::vector<double> candidates;  // strictly decreasing and positive: rounding can merge neighbours
  double previous = std::numeric_limits<double>::infinity();
  for (double m : list) {
    if (!(m < previous) || !(m > 0.0)) continue;
    previous = m;
    candidates.push_back(m);
  }

  RationalMatrix shifted = negated;
  const auto proves = [&](double m) {
    const mpq_class mq(m);
    for (int i = 0; i < shifted.rows(); ++i) shifted(i, i) = negated(i, i) - mq;
    return positiveDefinite(shifted);
  };
  if (proves(candidates.front())) return candidates.front();
  if (!positiveDefinite(negated)) return -1.0;
  // candidates[hi..] succeed (0 does), [..lo) fail.
  std::size_t lo = 1, hi = candidates.size();
  for (std::size_t step = 1; lo < candidates.size(); step *= 2) {
    const std::size_t probe = std::min(candidates.size() - 1, lo + step - 1);
    if (proves(candidates[probe])) {
      hi = probe;
      break;
    }
    lo = probe + 1;
  }
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (proves(candidates[mid]))
      hi = mid;
    else
      lo = mid + 1;
  }
  return hi < candidates.size() ? candidates[hi] : 0.0;
}

long double largestEigenvalue(const RationalMatrix& symmetric) {
  requireSymmetric(symmetric, "largestEigenvalue");
  require(symmetric.rows() > 0, "largestEigenvalue: empty matrix");
  using MatrixL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::SelfAdjointEigenSolver<MatrixL> es(symmetric.toLongDouble(), Eigen::EigenvaluesOnly);
  require(es.info() == Eigen::Success, "largestEigenvalue: eigensolver did not converge");
  return es.eigenvalues().maxCoeff();
}

}  // namespace obsctl::verify
