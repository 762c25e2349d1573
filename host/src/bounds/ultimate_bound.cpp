#include "bounds/ultimate_bound.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

namespace obsctl::bounds {
namespace {

using Q = verify::RationalMatrix;

mpq_class quadratic(const Q& P, const std::vector<mpq_class>& z) {
  mpq_class v = 0;
  for (int r = 0; r < P.rows(); ++r)
    for (int c = 0; c < P.cols(); ++c) v += z[static_cast<std::size_t>(r)] * P(r, c) * z[static_cast<std::size_t>(c)];
  return v;
}

// The vertices of [lo, hi] that can attain the max of w^T P w, found in double: with every
// input rounded once to double and n^2 products of three summed, |fl(w^T P w) - w^T P w| <=
// gamma_(n^2 + 4) |w|^T |P| |w| <= err (Higham's bound; err takes 2^-40 instead of about
// n^2 2^-53, so it holds with room to spare). A vertex below the double maximum by more than
// 2 err is below the true value at the double maximiser, so only the others need the exact
// value. Empty when the data are outside the range where that bound holds (a nonzero entry
// outside [1e-100, 1e100], so that a product of three could leave double's normal range):
// then every vertex is evaluated exactly.
std::vector<unsigned long> maximiserCandidates(const Q& P, const std::vector<mpq_class>& lo, const std::vector<mpq_class>& hi) {
  const int n = P.rows();
  const auto k = [](int i) { return static_cast<std::size_t>(i); };
  const auto normal = [](const mpq_class& q, double& d) {
    d = q.get_d();
    return sgn(q) == 0 || (std::isfinite(d) && std::abs(d) > 1e-100 && std::abs(d) < 1e100);
  };
  Eigen::MatrixXd p(n, n);
  std::vector<double> l(k(n)), u(k(n)), a(k(n));
  for (int r = 0; r < n; ++r) {
    if (!normal(lo[k(r)], l[k(r)]) || !normal(hi[k(r)], u[k(r)])) return {};
    a[k(r)] = std::max(std::abs(l[k(r)]), std::abs(u[k(r)]));
    for (int c = 0; c < n; ++c)
      if (!normal(P(r, c), p(r, c))) return {};
  }
  double scale = 0.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) scale += a[k(r)] * std::abs(p(r, c)) * a[k(c)];
  const double err = std::ldexp(scale, -40);
  std::vector<double> value(1UL << n);
  std::vector<double> w(k(n));
  for (unsigned long vertex = 0; vertex < value.size(); ++vertex) {
    for (int i = 0; i < n; ++i) w[k(i)] = ((vertex >> i) & 1UL) ? u[k(i)] : l[k(i)];
    double v = 0.0;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) v += w[k(r)] * p(r, c) * w[k(c)];
    value[vertex] = v;
  }
  const double top = *std::max_element(value.begin(), value.end());
  std::vector<unsigned long> out;
  for (unsigned long vertex = 0; vertex < value.size(); ++vertex)
    if (value[vertex] >= top - 2 * err) out.push_back(vertex);
  return out;
}

}  // namespace

mpq_class maxOverBox(const Q& P, const std::vector<mpq_class>& lo, const std::vector<mpq_class>& hi) {
  const int n = P.rows();
  mpq_class best = 0;
  std::vector<mpq_class> w(static_cast<std::size_t>(n));
  if (n <= 20) {
    const std::vector<unsigned long> candidates = maximiserCandidates(P, lo, hi);
    for (const unsigned long vertex : candidates) {
      for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = ((vertex >> i) & 1UL) ? hi[static_cast<std::size_t>(i)] : lo[static_cast<std::size_t>(i)];
      best = std::max(best, quadratic(P, w));
    }
    if (!candidates.empty()) return best;
  }
  if (n > 20) {  // 2^n vertices would be too many: |w|^T |P| |w| is above every one
    for (int i = 0; i < n; ++i) w[static_cast<std::size_t>(i)] = std::max(abs(lo[static_cast<std::size_t>(i)]), abs(hi[static_cast<std::size_t>(i)]));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) best += w[static_cast<std::size_t>(r)] * abs(P(r, c)) * w[static_cast<std::size_t>(c)];
    return best;
  }
  // The vertices in Gray-code order: each differs from the last in one coordinate i, so
  // v = w^T P w moves by d ((P w)_i + (P^T w)_i) + d^2 P_ii and P w, P^T w by d times a
  // column and a row of P: O(n) exact operations a vertex instead of O(n^2).
  const auto k = [](int i) { return static_cast<std::size_t>(i); };
  std::vector<mpq_class> pw(k(n)), ptw(k(n));
  for (int i = 0; i < n; ++i) w[k(i)] = lo[k(i)];
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      pw[k(r)] += P(r, c) * w[k(c)];
      ptw[k(c)] += P(r, c) * w[k(r)];
    }
  mpq_class v = 0, d, t;
  for (int r = 0; r < n; ++r) v += w[k(r)] * pw[k(r)];
  if (v > best) best = v;
  for (unsigned long step = 1; step < (1UL << n); ++step) {
    const int i = __builtin_ctzl(step);
    const bool toHi = ((step ^ (step >> 1)) >> i) & 1UL;  // the Gray code's bit i after the flip
    d = toHi ? hi[k(i)] - lo[k(i)] : lo[k(i)] - hi[k(i)];
    if (sgn(d) == 0) continue;
    t = pw[k(i)] + ptw[k(i)];
    v += d * t;
    v += d * d * P(i, i);
    for (int r = 0; r < n; ++r) {
      if (sgn(P(r, i)) != 0) pw[k(r)] += d * P(r, i);
      if (sgn(P(i, r)) != 0) ptw[k(r)] += d * P(i, r);
    }
    if (v > best) best = v;
  }
  return best;
}

namespace {

// a^T M a for a = e_i (+ sign e_j when j >= 0).
mpq_class along(const Q& M, int i, int j, int sign) {
  mpq_class v = M(i, i);
  if (j >= 0) v += M(j, j) + 2 * sign * M(i, j);
  return v;
}

}  // namespace

Q inverse(const Q& P) {
  const int n = P.rows();
  Q a = P, inv = Q::identity(n);
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    while (pivot < n && a(pivot, col) == 0) ++pivot;
    if (pivot == n) throw std::runtime_error("singular matrix");
    if (pivot != col)
      for (int c = 0; c < n; ++c) {
        std::swap(a(pivot, c), a(col, c));
        std::swap(inv(pivot, c), inv(col, c));
      }
    const mpq_class d = a(col, col);
    for (int c = 0; c < n; ++c) {
      a(col, c) /= d;
      inv(col, c) /= d;
    }
    for (int r = 0; r < n; ++r) {
      if (r == col || a(r, col) == 0) continue;
      const mpq_class f = a(r, col);
      for (int c = 0; c < n; ++c) {
        a(r, c) -= f * a(col, c);
        inv(r, c) -= f * inv(col, c);
      }
    }
  }
  return inv;
}

mpq_class sqrtAbove(const mpq_class& v) {
  if (v <= 0) return 0;
  double r = std::sqrt(v.get_d());
  mpq_class q(r);
  while (q * q < v) {
    r = std::nextafter(r, HUGE_VAL) * (1.0 + 1e-15);
    q = mpq_class(r);
  }
  return q;
}

mpq_class largestLevelInside(const Q& Pinv, const std::vector<mpq_class>& limit, const std::optional<StateBox>& box) {
  const int n = Pinv.rows() / 2;
  bool any = false;
  mpq_class best = 0;
  auto face = [&](const mpq_class& h, int i, int j) {  // a = e_i - e_j (j < 0: e_i)
    const mpq_class level = h * h / along(Pinv, i, j, -1);
    if (!any || level < best) best = level;
    any = true;
  };
  for (int i = 0; i < n; ++i) {
    std::vector<mpq_class> reach;  // each a distance from 0 to a face of x_i's and xhat_i's slab
    if (!limit.empty()) reach.push_back(limit[static_cast<std::size_t>(i)]);
    if (box) {
      reach.push_back(mpq_class(box->hi(i)));
      reach.push_back(-mpq_class(box->lo(i)));
    }
    for (const mpq_class& h : reach) {
      face(h, i, -1);     // x_i
      face(h, i, n + i);  // xhat_i = x_i - e_i
    }
  }
  return best;
}

namespace {

struct Norms {
  Q Pinv;
  std::vector<mpq_class> beta;  // >= sqrt((P^-1)_ii)
  mpq_class kappa, m, lambda;   // upper bounds
};

Norms norms(const Q& P, const mpq_class& rho, const codegen::FixedPointRounding& w) {
  Norms r;
  const int n2 = P.rows();
  r.Pinv = inverse(P);
  r.beta.resize(static_cast<std::size_t>(n2));
  for (int i = 0; i < n2; ++i) r.beta[static_cast<std::size_t>(i)] = sqrtAbove(r.Pinv(i, i));
  // The part of w that grows with z: |w_i| <= sum_j rel_ij |z_j| <= sqrt(V) (rel beta)_i.
  std::vector<mpq_class> g(static_cast<std::size_t>(n2)), minusG(static_cast<std::size_t>(n2));
  for (int i = 0; i < n2; ++i) {
    for (int j = 0; j < n2; ++j)
      g[static_cast<std::size_t>(i)] += w.rel[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * r.beta[static_cast<std::size_t>(j)];
    minusG[static_cast<std::size_t>(i)] = -g[static_cast<std::size_t>(i)];
  }
  r.kappa = sqrtAbove(maxOverBox(P, minusG, g));
  r.m = sqrtAbove(maxOverBox(P, w.lo, w.hi));
  r.lambda = sqrtAbove(rho) + r.kappa;
  return r;
}

}  // namespace

bool provesInvariantLevel(const Q& P, const mpq_class& rho, const codegen::FixedPointRounding& w, const mpq_class& c) {
  const Norms r = norms(P, rho, w);
  if (r.lambda >= 1) return false;
  const mpq_class room = 1 - r.lambda;
  return room * room * c >= r.m * r.m;
}

UltimateBound ultimateBound(const Spec& spec, const Q& P, const mpq_class& rho, const codegen::FixedPointRounding& w) {
  UltimateBound out;
  const int n2 = P.rows(), n = n2 / 2;
  out.rho = rho.get_d();
  const Norms nr = norms(P, rho, w);
  const Q& Pinv = nr.Pinv;
  const std::vector<mpq_class>& beta = nr.beta;
  for (int i = 0; i < n2; ++i)
    out.delta.push_back(mpq_class(std::max(mpq_class(abs(w.lo[static_cast<std::size_t>(i)])), mpq_class(abs(w.hi[static_cast<std::size_t>(i)])))).get_d());
  const mpq_class& kappa = nr.kappa;
  const mpq_class& m = nr.m;
  const mpq_class& lambda = nr.lambda;
  out.kappa = kappa.get_d();
  out.noiseNorm = m.get_d();
  out.lambda = lambda.get_d();

  std::vector<mpq_class> limit;
  for (int i = 0; i < n; ++i) {
    mpq_class top(2147483647);
    mpq_div_2exp(top.get_mpq_t(), top.get_mpq_t(), static_cast<mp_bitcnt_t>(w.stateFrac[static_cast<std::size_t>(i)]));
    limit.push_back(top);
  }
  const mpq_class cValid = largestLevelInside(Pinv, limit, spec.box);
  out.cValid = cValid.get_d();
  std::vector<mpq_class> z0(static_cast<std::size_t>(n2));
  for (int i = 0; i < n; ++i) {
    z0[static_cast<std::size_t>(i)] = mpq_class(spec.design.x0(i));
    z0[static_cast<std::size_t>(n + i)] = mpq_class(spec.design.x0(i)) - mpq_class(spec.design.xhat0(i));
  }
  const mpq_class v0 = quadratic(P, z0);
  out.v0 = v0.get_d();
  out.startInside = v0 <= cValid;
  if (lambda >= 1) {
    out.failure = "the rounding's state-proportional part (kappa = " + std::to_string(out.kappa) +
                  ") uses up the decay (1 - sqrt(rho) = " + std::to_string(1 - std::sqrt(out.rho)) + ")";
    return out;
  }
  const mpq_class sqrtC = m / (1 - lambda);
  const mpq_class c = sqrtC * sqrtC;
  out.c = c.get_d();
  out.cExact = c;
  for (int i = 0; i < n2; ++i) out.bound.push_back(mpq_class(sqrtC * beta[static_cast<std::size_t>(i)]).get_d());
  if (c > cValid) {
    out.failure = "the invariant level reaches a state's saturation";
    return out;
  }
  out.proven = true;
  return out;
}

}  // namespace obsctl::bounds
