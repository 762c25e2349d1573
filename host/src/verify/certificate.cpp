#include "verify/certificate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "verify/exact.hpp"

namespace obsctl::verify {
namespace {

using Q = RationalMatrix;

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

Q exact(const Eigen::MatrixXd& m) { return Q::fromDouble(m); }

Q vertexA(const Polytope& poly, unsigned mask) {
  Q a = exact(poly.A);
  const std::vector<double> v = Polytope::values(poly.fCoords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) a(poly.fCoords[k].row, poly.fCoords[k].col) += mpq_class(v[k]);
  return a;
}

Q vertexG(const Polytope& poly, unsigned mask) {
  Q g = exact(poly.C);
  const std::vector<double> v = Polytope::values(poly.gCoords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) g(poly.gCoords[k].row, poly.gCoords[k].col) += mpq_class(v[k]);
  return g;
}

void addParameters(VertexReport& r, const std::string& prefix, const std::vector<PolytopeCoordinate>& coords,
                   unsigned mask) {
  const std::vector<double> v = Polytope::values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) r.parameters.emplace_back(prefix + " " + coords[k].label(), v[k]);
}

double frobenius(const Q& s) {
  long double sum = 0.0L;
  for (int r = 0; r < s.rows(); ++r)
    for (int c = 0; c < s.cols(); ++c) {
      const long double v = s(r, c).get_d();
      sum += v * v;
    }
  return static_cast<double>(std::sqrt(sum));
}

void record(Certificate& cert, CheckResult result) { cert.worst = std::max(cert.worst, result); }

// Proves block < 0 with a margin relative to the block's size, and records the outcome.
void judge(VertexReport& r, const Q& block, double required, Certificate& cert) {
  // A block built from a Pc or P0 that is not exactly symmetric (requirePositive has said
  // so) has no sign to prove: the vertex fails instead of the check stopping.
  for (int i = 0; i < block.rows(); ++i)
    for (int j = 0; j < i; ++j)
      if (block(i, j) != block(j, i)) {
        r.result = CheckResult::NotDefinite;
        record(cert, r.result);
        cert.failures.push_back("vertex " + r.label + ": the block is not symmetric");
        cert.vertices.push_back(r);
        return;
      }
  r.largestEigenvalue = static_cast<double>(largestEigenvalue(block));
  const double scale = std::max(frobenius(block), std::numeric_limits<double>::min());
  r.size = scale;
  r.margin = provenNegativeMargin(block, -r.largestEigenvalue);
  r.relativeMargin = r.margin >= 0.0 ? r.margin / scale : -1.0;
  r.result = r.margin < 0.0                   ? CheckResult::NotDefinite
             : r.relativeMargin >= required ? CheckResult::Proven
                                            : CheckResult::ThinMargin;
  record(cert, r.result);
  if (!r.ok())
    cert.failures.push_back("vertex " + r.label + ": largest eigenvalue " + number(r.largestEigenvalue) +
                            (r.margin >= 0.0 ? ", proven margin " + number(r.relativeMargin) + " (relative) below the required " + number(required)
                                             : ", not proven negative definite"));
  cert.vertices.push_back(r);
}

void requirePositive(const Q& m, const std::string& what, Certificate& cert) {
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < r; ++c)
      if (m(r, c) != m(c, r)) {
        cert.failures.push_back(what + " is not symmetric");
        record(cert, CheckResult::NotDefinite);
        return;
      }
  if (!isPositiveDefinite(m)) {
    cert.failures.push_back(what + " is not positive definite (exact check)");
    record(cert, CheckResult::NotDefinite);
  }
}

// Each certify* starts from Proven (record() only worsens it); no vertex proves nothing.
Certificate start(std::string claim) {
  Certificate cert;
  cert.claim = std::move(claim);
  cert.worst = CheckResult::Proven;
  return cert;
}

void finish(Certificate& cert) {
  if (cert.vertices.empty()) record(cert, CheckResult::NotDefinite);
  cert.certified = cert.worst == CheckResult::Proven;
  cert.minMargin = std::numeric_limits<double>::infinity();
  cert.minRelativeMargin = std::numeric_limits<double>::infinity();
  for (const auto& v : cert.vertices) {
    cert.minMargin = std::min(cert.minMargin, v.margin);
    cert.minRelativeMargin = std::min(cert.minRelativeMargin, v.relativeMargin);
  }
  if (cert.vertices.empty()) cert.minMargin = cert.minRelativeMargin = -1.0;
}

Q stack(const Q& top, const Q& bottom) {
  Q out(top.rows() + bottom.rows(), top.cols());
  out.setBlock(0, 0, top);
  out.setBlock(top.rows(), 0, bottom);
  return out;
}

}  // namespace

std::string vertexLabel(const std::string& prefix, const std::vector<PolytopeCoordinate>& coords, unsigned mask) {
  std::string s;
  const std::vector<double> v = Polytope::values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) {
    s += (s.empty() ? "" : " ") + prefix;
    if (coords.size() > 1) s += "(" + coords[k].label() + ")";
    s += "=" + number(v[k]);
  }
  return s;
}

Certificate certifyAugmented(const Polytope& poly, const CostTerms& cost, const Eigen::MatrixXd& K,
                             const Eigen::MatrixXd& L, const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& P0,
                             double required) {
  Certificate cert = start("dV/dt + [x;u]^T M+ [x;u] + 2 mu V < 0 at every vertex (a_c, a_o, b) of the augmented system");
  const int n = static_cast<int>(poly.A.rows());
  const int m = static_cast<int>(poly.B.cols());
  const Q pc = exact(Pc), p0 = exact(P0), k = exact(K), l = exact(L), b = exact(poly.B);
  const Q mplus = exact(cost.Mplus);
  const mpq_class twoMu = 2 * mpq_class(cost.mu);
  requirePositive(pc, "Pc", cert);
  requirePositive(p0, "P0", cert);
  if (!(cost.M.array() == cost.Mplus.array()).all()) requirePositive(mplus - exact(cost.M), "M+ - M", cert);

  Q t(n + m, 2 * n);  // [x; u] = T [x; e]
  t.setBlock(0, 0, Q::identity(n));
  t.setBlock(n, 0, Q(m, n) - k);
  t.setBlock(n, n, k);
  const Q qt = t.transpose() * mplus * t;
  const Q bk = b * k;
  const Q pcbk = pc * bk;
  for (int ac = 0; ac < poly.fVertexCount(); ++ac) {
    const Q pcAcl = pc * (vertexA(poly, static_cast<unsigned>(ac)) - bk);
    for (int ao = 0; ao < poly.fVertexCount(); ++ao)
      for (int bm = 0; bm < poly.gVertexCount(); ++bm) {
        const Q p0Ao = p0 * (vertexA(poly, static_cast<unsigned>(ao)) - l * vertexG(poly, static_cast<unsigned>(bm)));
        Q block(2 * n, 2 * n);
        block.setBlock(0, 0, hermitianPart(pcAcl) + twoMu * pc);
        block.setBlock(0, n, pcbk);
        block.setBlock(n, 0, pcbk.transpose());
        block.setBlock(n, n, hermitianPart(p0Ao) + twoMu * p0);
        VertexReport r;
        addParameters(r, "a_c", poly.fCoords, static_cast<unsigned>(ac));
        addParameters(r, "a_o", poly.fCoords, static_cast<unsigned>(ao));
        addParameters(r, "b", poly.gCoords, static_cast<unsigned>(bm));
        for (const std::string& part : {vertexLabel("a_c", poly.fCoords, static_cast<unsigned>(ac)),
                                        vertexLabel("a_o", poly.fCoords, static_cast<unsigned>(ao)),
                                        vertexLabel("b", poly.gCoords, static_cast<unsigned>(bm))})
          if (!part.empty()) r.label += (r.label.empty() ? "" : " ") + part;
        if (r.label.empty()) r.label = "(single vertex)";
        judge(r, block + qt, required, cert);
      }
  }
  finish(cert);
  return cert;
}

Certificate certifyController(const Polytope& poly, const CostTerms& cost, const Eigen::MatrixXd& K,
                              const Eigen::MatrixXd& Pc, double required) {
  Certificate cert = start("He(Pc (A(a_c) - B K)) + [I; -K]^T M+ [I; -K] + 2 mu Pc < 0 at every vertex a_c");
  const int n = static_cast<int>(poly.A.rows());
  const Q pc = exact(Pc), k = exact(K), b = exact(poly.B);
  requirePositive(pc, "Pc", cert);
  const Q ik = stack(Q::identity(n), Q(k.rows(), n) - k);
  const Q cross = ik.transpose() * exact(cost.Mplus) * ik;
  for (int ac = 0; ac < poly.fVertexCount(); ++ac) {
    const Q block = hermitianPart(pc * (vertexA(poly, static_cast<unsigned>(ac)) - b * k)) +
                    (2 * mpq_class(cost.mu)) * pc + cross;
    VertexReport r;
    addParameters(r, "a_c", poly.fCoords, static_cast<unsigned>(ac));
    r.label = vertexLabel("a_c", poly.fCoords, static_cast<unsigned>(ac));
    if (r.label.empty()) r.label = "(single vertex)";
    judge(r, block, required, cert);
  }
  finish(cert);
  return cert;
}

Certificate certifyObserver(const Polytope& poly, double mu, const Eigen::MatrixXd& L, const Eigen::MatrixXd& P0,
                            double required) {
  Certificate cert = start("He(P0 (A(a_o) - L G(b))) + 2 mu P0 < 0 at every vertex (a_o, b)");
  const Q p0 = exact(P0), l = exact(L);
  requirePositive(p0, "P0", cert);
  for (int ao = 0; ao < poly.fVertexCount(); ++ao)
    for (int bm = 0; bm < poly.gVertexCount(); ++bm) {
      const Q ao_ = vertexA(poly, static_cast<unsigned>(ao)) - l * vertexG(poly, static_cast<unsigned>(bm));
      const Q block = hermitianPart(p0 * ao_) + (2 * mpq_class(mu)) * p0;
      VertexReport r;
      addParameters(r, "a_o", poly.fCoords, static_cast<unsigned>(ao));
      addParameters(r, "b", poly.gCoords, static_cast<unsigned>(bm));
      for (const std::string& part : {vertexLabel("a_o", poly.fCoords, static_cast<unsigned>(ao)),
                                      vertexLabel("b", poly.gCoords, static_cast<unsigned>(bm))})
        if (!part.empty()) r.label += (r.label.empty() ? "" : " ") + part;
      if (r.label.empty()) r.label = "(single vertex)";
      judge(r, block, required, cert);
    }
  finish(cert);
  return cert;
}

namespace {
double spectralAbscissa(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(a, false);
  return eig.eigenvalues().real().maxCoeff();
}
}  // namespace

std::vector<VertexModes> controllerModes(const Polytope& poly, const Eigen::MatrixXd& K) {
  std::vector<VertexModes> out;
  for (int ac = 0; ac < poly.fVertexCount(); ++ac) {
    const std::string label = vertexLabel("a_c", poly.fCoords, static_cast<unsigned>(ac));
    out.push_back({label.empty() ? "(single vertex)" : label,
                   spectralAbscissa(poly.vertexA(static_cast<unsigned>(ac)) - poly.B * K)});
  }
  return out;
}

std::vector<VertexModes> observerModes(const Polytope& poly, const Eigen::MatrixXd& L) {
  std::vector<VertexModes> out;
  for (int ao = 0; ao < poly.fVertexCount(); ++ao)
    for (int bm = 0; bm < poly.gVertexCount(); ++bm) {
      std::string label = vertexLabel("a_o", poly.fCoords, static_cast<unsigned>(ao));
      const std::string b = vertexLabel("b", poly.gCoords, static_cast<unsigned>(bm));
      if (!b.empty()) label += (label.empty() ? "" : " ") + b;
      out.push_back({label.empty() ? "(single vertex)" : label,
                     spectralAbscissa(poly.vertexA(static_cast<unsigned>(ao)) -
                                      L * poly.vertexG(static_cast<unsigned>(bm)))});
    }
  return out;
}

}  // namespace obsctl::verify
