#include "solver/infeasibility_certificate.hpp"

#include <gmpxx.h>

#include <cmath>
#include <sstream>

#include "verify/exact.hpp"

namespace obsctl::solver {
namespace {

using verify::RationalMatrix;

struct Entry {
  int block, row, col;
  mpq_class value;
};
using SparseRational = std::vector<Entry>;  // both triangles listed

// (M + M^T) / 2, exactly: what "M >= 0" means, and how CSDP reads the data.
RationalMatrix symmetricPart(const Eigen::MatrixXd& m) {
  const RationalMatrix q = RationalMatrix::fromDouble(m);
  RationalMatrix out(q.rows(), q.cols());
  for (int i = 0; i < q.rows(); ++i)
    for (int j = 0; j < q.cols(); ++j) out(i, j) = (q(i, j) + q(j, i)) / 2;
  return out;
}

// Each variable's coefficients over all blocks, symmetrised.
std::vector<SparseRational> coefficients(const SdpProblem& p) {
  std::vector<SparseRational> out(static_cast<std::size_t>(p.numVariables));
  for (std::size_t b = 0; b < p.blocks.size(); ++b)
    for (const auto& [var, f] : p.blocks[b].coefficients) {
      const RationalMatrix s = symmetricPart(Eigen::MatrixXd(f));
      for (int i = 0; i < s.rows(); ++i)
        for (int j = 0; j < s.cols(); ++j)
          if (sgn(s(i, j)) != 0) out[static_cast<std::size_t>(var)].push_back({static_cast<int>(b), i, j, s(i, j)});
    }
  return out;
}

// Solves G mu = r exactly by Gaussian elimination; a zero pivot column is skipped (mu = 0
// there), and a row left as 0 = r_i != 0 means no solution.
bool solveExactly(std::vector<std::vector<mpq_class>> g, std::vector<mpq_class> r, std::vector<mpq_class>& mu) {
  const std::size_t k = r.size();
  std::vector<std::size_t> pivotCol(k, k);
  std::size_t row = 0;
  for (std::size_t col = 0; col < k && row < k; ++col) {
    std::size_t pivot = k;
    for (std::size_t i = row; i < k; ++i)
      if (sgn(g[i][col]) != 0) {
        pivot = i;
        break;
      }
    if (pivot == k) continue;
    std::swap(g[row], g[pivot]);
    std::swap(r[row], r[pivot]);
    for (std::size_t i = 0; i < k; ++i) {
      if (i == row || sgn(g[i][col]) == 0) continue;
      const mpq_class factor = g[i][col] / g[row][col];
      for (std::size_t j = col; j < k; ++j) g[i][j] -= factor * g[row][j];
      r[i] -= factor * r[row];
    }
    pivotCol[row] = col;
    ++row;
  }
  for (std::size_t i = row; i < k; ++i)
    if (sgn(r[i]) != 0) return false;
  mu.assign(k, 0);
  for (std::size_t i = 0; i < row; ++i) mu[pivotCol[i]] = r[i] / g[i][pivotCol[i]];
  return true;
}

double frobenius(const std::vector<RationalMatrix>& x) {
  long double sum = 0.0L;
  for (const RationalMatrix& m : x)
    for (int i = 0; i < m.rows(); ++i)
      for (int j = 0; j < m.cols(); ++j) {
        const long double v = m(i, j).get_d();
        sum += v * v;
      }
  return static_cast<double>(std::sqrt(sum));
}


// One try at a given rank threshold: X_b ~ W_b W_b^T with W_b = V_b diag(sqrt(lambda)) over
// the eigenvalues above threshold * max(lambda); the certificate is sought as
// W (I + E) W^T with E_b symmetric, which is positive semidefinite whenever every I + E_b is
// (congruence; W is any rational matrix, its rounding costs nothing). The exact correction
// happens in E: E = -sum_j mu_j (W^T F_j W), G mu = r, r_i = tr(W^T F_i W),
// G_ij = tr(W^T F_i W W^T F_j W). In these coordinates a small relative residual gives a
// small ||E||, whatever the spread of X's eigenvalues, and dropping X's null space lets a
// singular certificate (as CSDP's usually are) survive.
InfeasibilityProof tryRank(const SdpProblem& problem, const std::vector<Eigen::MatrixXd>& X, double threshold) {
  InfeasibilityProof proof;
  const std::size_t blocks = X.size();
  const auto k = static_cast<std::size_t>(problem.numVariables);
  std::vector<RationalMatrix> w(blocks);
  std::vector<int> ranks(blocks);
  // The threshold is relative to the largest eigenvalue over ALL blocks: a block that is
  // negligible as a whole is dropped entirely (in an exact certificate it is often zero,
  // e.g. X_b must vanish when tr(F_i X_b) = 0 is forced by a definite F_i).
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eigs;
  double top = 0.0;
  for (std::size_t b = 0; b < blocks; ++b) {
    eigs.emplace_back(0.5 * (X[b] + X[b].transpose()));
    top = std::max(top, eigs.back().eigenvalues().maxCoeff());
  }
  for (std::size_t b = 0; b < blocks; ++b) {
    const Eigen::MatrixXd& sym = X[b];
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& eig = eigs[b];
    std::vector<Eigen::Index> kept;
    for (Eigen::Index i = 0; i < sym.rows(); ++i)
      if (top > 0.0 && eig.eigenvalues()(i) > threshold * top) kept.push_back(i);
    const int r = static_cast<int>(kept.size());
    ranks[b] = r;
    Eigen::MatrixXd factor(sym.rows(), r);
    for (int c = 0; c < r; ++c) {
      const Eigen::Index e = kept[static_cast<std::size_t>(c)];
      factor.col(c) = eig.eigenvectors().col(e) * std::sqrt(eig.eigenvalues()(e));
    }
    w[b] = RationalMatrix::fromDouble(factor);
  }
  // Each variable's coefficient seen through W: per block, W^T F W (r x r), summed over
  // F's entries (sparse) as F_pq w_p^T w_q.
  const std::vector<SparseRational> f = coefficients(problem);
  std::vector<std::vector<RationalMatrix>> reduced(k);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t b = 0; b < blocks; ++b) reduced[i].emplace_back(ranks[b], ranks[b]);
    for (const Entry& e : f[i]) {
      const RationalMatrix& wb = w[static_cast<std::size_t>(e.block)];
      RationalMatrix& target = reduced[i][static_cast<std::size_t>(e.block)];
      for (int a = 0; a < wb.cols(); ++a) {
        if (sgn(wb(e.row, a)) == 0) continue;
        const mpq_class left = e.value * wb(e.row, a);
        for (int c = 0; c < wb.cols(); ++c) target(a, c) += left * wb(e.col, c);
      }
    }
  }
  std::vector<RationalMatrix> s0;
  for (std::size_t b = 0; b < blocks; ++b) s0.push_back(RationalMatrix::identity(ranks[b]));
  std::vector<RationalMatrix> v = w, vt;
  for (std::size_t b = 0; b < blocks; ++b) vt.push_back(w[b].transpose());
  const auto trace = [](const RationalMatrix& a, const RationalMatrix& b) {  // tr(A B), both symmetric
    mpq_class sum = 0;
    for (int i = 0; i < a.rows(); ++i)
      for (int j = 0; j < a.cols(); ++j) sum += a(i, j) * b(j, i);
    return sum;
  };
  std::vector<mpq_class> r(k);
  double worstResidual = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t b = 0; b < blocks; ++b) r[i] += trace(reduced[i][b], s0[b]);
    worstResidual = std::max(worstResidual, std::abs(r[i].get_d()));
  }
  std::vector<std::vector<mpq_class>> g(k, std::vector<mpq_class>(k));
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i; j < k; ++j) {
      mpq_class sum = 0;
      for (std::size_t b = 0; b < blocks; ++b) sum += trace(reduced[i][b], reduced[j][b]);
      g[i][j] = g[j][i] = sum;
    }
  std::ostringstream why;
  why << "rank threshold " << threshold << ", largest residual |tr(F_i X)| " << worstResidual << ": ";
  std::vector<mpq_class> mu;
  if (!solveExactly(g, r, mu)) {
    why << "the residuals are not in the span of the F_i seen through X's range: not a certificate";
    proof.account = why.str();
    return proof;
  }
  std::vector<RationalMatrix> corrected = s0;
  for (std::size_t j = 0; j < k; ++j) {
    if (sgn(mu[j]) == 0) continue;
    for (std::size_t b = 0; b < blocks; ++b) corrected[b] = corrected[b] - mu[j] * reduced[j][b];
  }
  std::vector<RationalMatrix> delta;
  for (std::size_t b = 0; b < blocks; ++b) delta.push_back(corrected[b] - s0[b]);
  why << "exact correction ||Delta||/||X|| " << (frobenius(s0) > 0.0 ? frobenius(delta) / frobenius(s0) : 0.0) << ", ";
  for (std::size_t b = 0; b < blocks; ++b) {
    if (ranks[b] == 0) continue;
    const verify::Inertia in = verify::inertia(corrected[b]);
    if (in.negative > 0) {
      why << "the corrected X is not positive semidefinite in block " << b << ": not a certificate";
      proof.account = why.str();
      return proof;
    }
  }
  mpq_class value = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    if (ranks[b] == 0) continue;
    const RationalMatrix xb = v[b] * corrected[b] * vt[b];
    value += trace(symmetricPart(problem.blocks[b].constant), xb);
  }
  if (sgn(value) >= 0) {
    why << "tr(F0 X) = " << value.get_d() << " >= 0 after the correction: not a certificate";
    proof.account = why.str();
    return proof;
  }
  proof.proven = true;
  why << "proven exactly: X >= 0, tr(F_i X) = 0 for every i, tr(F0 X) = " << value.get_d() << " < 0";
  proof.account = why.str();
  return proof;
}

}  // namespace

InfeasibilityProof checkInfeasibilityCertificate(const SdpProblem& problem, const std::vector<Eigen::MatrixXd>& X,
                                                 int maxVariables) {
  InfeasibilityProof proof;
  if (X.size() != problem.blocks.size()) {
    proof.account = "no certificate to check (the solver returned " + std::to_string(X.size()) + " of " +
                    std::to_string(problem.blocks.size()) + " blocks of X)";
    return proof;
  }
  if (problem.numVariables > maxVariables) {
    proof.account = "certificate not checked: " + std::to_string(problem.numVariables) +
                    " variables is beyond the exact check's limit of " + std::to_string(maxVariables);
    return proof;
  }
  for (std::size_t b = 0; b < X.size(); ++b)
    if (X[b].rows() != problem.blocks[b].size || X[b].cols() != problem.blocks[b].size || !X[b].allFinite()) {
      proof.account = "no certificate to check (block " + std::to_string(b) + " of X is malformed)";
      return proof;
    }
  for (const double threshold : {1e-9, 1e-6}) {
    proof = tryRank(problem, X, threshold);
    if (proof.proven) return proof;
  }
  return proof;
}

}  // namespace obsctl::solver
