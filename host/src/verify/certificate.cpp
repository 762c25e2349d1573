#include "verify/certificate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "verify/exact.hpp"
#include "verify/vertex_check.hpp"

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
  Certificate cert = startCertificate("dV/dt + [x;u]^T M+ [x;u] + 2 mu V < 0 at every vertex (a_c, a_o, b) of the augmented system");
  const int n = static_cast<int>(poly.A.rows());
  const int m = static_cast<int>(poly.B.cols());
  const Q pc = exact(Pc), p0 = exact(P0), k = exact(K), l = exact(L), b = exact(poly.B);
  const Q mplus = exact(cost.Mplus);
  const mpq_class twoMu = 2 * mpq_class(cost.mu);
  requirePositiveDefinite(pc, "Pc", cert);
  requirePositiveDefinite(p0, "P0", cert);
  if (!(cost.M.array() == cost.Mplus.array()).all()) requirePositiveDefinite(mplus - exact(cost.M), "M+ - M", cert);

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
        judgeNegativeDefinite(r, block + qt, required, cert);
      }
  }
  finishCertificate(cert);
  return cert;
}

Certificate certifyController(const Polytope& poly, const CostTerms& cost, const Eigen::MatrixXd& K,
                              const Eigen::MatrixXd& Pc, double required) {
  Certificate cert = startCertificate("He(Pc (A(a_c) - B K)) + [I; -K]^T M+ [I; -K] + 2 mu Pc < 0 at every vertex a_c");
  const int n = static_cast<int>(poly.A.rows());
  const Q pc = exact(Pc), k = exact(K), b = exact(poly.B);
  requirePositiveDefinite(pc, "Pc", cert);
  const Q ik = stack(Q::identity(n), Q(k.rows(), n) - k);
  const Q cross = ik.transpose() * exact(cost.Mplus) * ik;
  for (int ac = 0; ac < poly.fVertexCount(); ++ac) {
    const Q block = hermitianPart(pc * (vertexA(poly, static_cast<unsigned>(ac)) - b * k)) +
                    (2 * mpq_class(cost.mu)) * pc + cross;
    VertexReport r;
    addParameters(r, "a_c", poly.fCoords, static_cast<unsigned>(ac));
    r.label = vertexLabel("a_c", poly.fCoords, static_cast<unsigned>(ac));
    if (r.label.empty()) r.label = "(single vertex)";
    judgeNegativeDefinite(r, block, required, cert);
  }
  finishCertificate(cert);
  return cert;
}

Certificate certifyObserver(const Polytope& poly, double mu, const Eigen::MatrixXd& L, const Eigen::MatrixXd& P0,
                            double required) {
  Certificate cert = startCertificate("He(P0 (A(a_o) - L G(b))) + 2 mu P0 < 0 at every vertex (a_o, b)");
  const Q p0 = exact(P0), l = exact(L);
  requirePositiveDefinite(p0, "P0", cert);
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
      judgeNegativeDefinite(r, block, required, cert);
    }
  finishCertificate(cert);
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
