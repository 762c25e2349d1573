#include "bounds/loop_vertices.hpp"

#include <sstream>

#include "relax/relaxed_design.hpp"

namespace obsctl::bounds {
namespace {

using Q = verify::RationalMatrix;

Q withCoords(const Eigen::MatrixXd& base, const std::vector<PolytopeCoordinate>& coords, unsigned mask) {
  Q m = Q::fromDouble(base);
  const std::vector<double> v = Polytope::values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) m(coords[k].row, coords[k].col) += mpq_class(v[k]);
  return m;
}

std::string labelOf(const std::string& prefix, const std::vector<PolytopeCoordinate>& coords, unsigned mask) {
  std::ostringstream s;
  const std::vector<double> v = Polytope::values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) s << (k ? " " : "") << prefix << (coords.size() > 1 ? "(" + coords[k].label() + ")" : "") << "=" << v[k];
  return s.str();
}

}  // namespace

std::string noiseNotCovered(const Spec& spec) {
  const std::vector<double> zero(static_cast<std::size_t>(spec.n() + spec.m()), 0.0);
  for (int j = 0; j < spec.p(); ++j) {
    const symbolic::Expression& g = spec.g[static_cast<std::size_t>(j)];
    if (g.evaluate(zero) != 0.0) return "g" + std::to_string(j + 1) + "(0) is not 0: its noise does not vanish with the state";
    for (int c = 0; c < spec.m(); ++c)
      if (const symbolic::Expression d = g.derivative(static_cast<std::size_t>(spec.n() + c));
          !d.isConstant() || d.evaluate(zero) != 0.0)
        return "g" + std::to_string(j + 1) + " depends on u: its noise is not a function of the state alone";
  }
  return {};
}

std::string verticesNotCovered(const Spec& spec, const Polytope& poly) {
  const relax::Choice c = relax::chooseRelaxation(spec, poly);
  if (c.relaxation == "vertices") return {};
  return "design.relaxation = \"" + c.relaxation + "\" (" + c.reason + "): checked at the vertices only, so not for this design";
}

std::vector<LoopVertex> loopVertices(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                     const Eigen::MatrixXd& L, const Noise& noise) {
  const int n = spec.n();
  const Q k = Q::fromDouble(K), l = Q::fromDouble(L), bk = Q::fromDouble(poly.B) * k;
  const Q a = Q::fromDouble(spec.A);
  const bool noisy = noise.amplitudeY != 0.0;
  const std::vector<mpq_class> sigmas =
      noisy ? std::vector<mpq_class>{mpq_class(-noise.amplitudeY), mpq_class(noise.amplitudeY)} : std::vector<mpq_class>{0};
  const int outputMasks = noisy ? poly.gVertexCount() : 1;
  const int fCount = poly.fVertexCount(), gCount = poly.gVertexCount();
  // Each block depends on a few of the coordinates only, so it is formed once per value of
  // those (exact arithmetic: the same rationals as forming it per vertex).
  std::vector<Q> jfs, cleanPlant;  // per a_c: Jf(a_c), and A + Jf(a_c) - B K (sigma = 0)
  std::vector<std::string> acLabels;
  for (int ac = 0; ac < fCount; ++ac) {
    jfs.push_back(withCoords(poly.A, poly.fCoords, static_cast<unsigned>(ac)) - a);
    cleanPlant.push_back(a + jfs.back() - bk);
    acLabels.push_back(labelOf("a_c", poly.fCoords, static_cast<unsigned>(ac)));
  }
  std::vector<Q> observers;  // per (a_o, b): A(a_o) - L C(b)
  std::vector<std::string> aoLabels, bLabels, b2Labels;
  std::vector<Q> lgs;  // per b'': L C(b'')
  for (int b = 0; b < gCount; ++b) {
    bLabels.push_back(labelOf("b", poly.gCoords, static_cast<unsigned>(b)));
    b2Labels.push_back(noisy ? labelOf("b''", poly.gCoords, static_cast<unsigned>(b)) : std::string());
    lgs.push_back(l * withCoords(poly.C, poly.gCoords, static_cast<unsigned>(b)));
  }
  for (int ao = 0; ao < fCount; ++ao) {
    const Q aO = withCoords(poly.A, poly.fCoords, static_cast<unsigned>(ao));
    aoLabels.push_back(labelOf("a_o", poly.fCoords, static_cast<unsigned>(ao)));
    for (int b = 0; b < gCount; ++b) observers.push_back(aO - lgs[static_cast<std::size_t>(b)]);
  }
  const auto at = [](int i) { return static_cast<std::size_t>(i); };
  std::vector<LoopVertex> out;
  for (int ac = 0; ac < fCount; ++ac) {
    const Q& jf = jfs[at(ac)];  // the whole Jacobian of f at the controller's mean-value point
    for (int ao = 0; ao < fCount; ++ao) {
      for (int b = 0; b < gCount; ++b) {
        const Q& observer = observers[at(ao * gCount + b)];
        for (int b2 = 0; b2 < outputMasks; ++b2) {
          const Q& lg = lgs[at(b2)];
          for (const mpq_class& sigma : sigmas) {
            const mpq_class sf = noise.onF ? sigma : mpq_class(0);
            LoopVertex v{Q(2 * n, 2 * n), {}};
            Q& phi = v.phi;
            // A + (1 + sf) Jf - B K, as the clean plant block plus sf Jf.
            phi.setBlock(0, 0, sgn(sf) == 0 ? cleanPlant[at(ac)] : cleanPlant[at(ac)] + sf * jf);
            phi.setBlock(0, n, bk);
            if (noisy) phi.setBlock(n, 0, sf * jf - sigma * lg);
            phi.setBlock(n, n, observer);
            for (const std::string* part : {&acLabels[at(ac)], &aoLabels[at(ao)], &bLabels[at(b)], &b2Labels[at(b2)]})
              if (!part->empty()) v.label += (v.label.empty() ? "" : " ") + *part;
            if (noisy) v.label += (v.label.empty() ? "" : " ") + ("sigma=" + std::to_string(sigma.get_d()));
            if (v.label.empty()) v.label = "(single vertex)";
            out.push_back(std::move(v));
          }
        }
      }
    }
  }
  return out;
}

std::vector<verify::RationalMatrix> eulerSteps(const std::vector<LoopVertex>& vertices, double rateHz) {
  std::vector<Q> out;
  const mpq_class h = 1 / mpq_class(rateHz);
  for (const LoopVertex& v : vertices) out.push_back(Q::identity(v.phi.rows()) + h * v.phi);
  return out;
}

}  // namespace obsctl::bounds
