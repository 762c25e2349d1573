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
  std::vector<LoopVertex> out;
  for (int ac = 0; ac < poly.fVertexCount(); ++ac) {
    const Q aC = withCoords(poly.A, poly.fCoords, static_cast<unsigned>(ac));
    const Q jf = aC - a;  // the whole Jacobian of f at the controller's mean-value point
    for (int ao = 0; ao < poly.fVertexCount(); ++ao) {
      const Q aO = withCoords(poly.A, poly.fCoords, static_cast<unsigned>(ao));
      for (int b = 0; b < poly.gVertexCount(); ++b) {
        const Q observer = aO - l * withCoords(poly.C, poly.gCoords, static_cast<unsigned>(b));
        for (int b2 = 0; b2 < outputMasks; ++b2) {
          const Q lg = l * withCoords(poly.C, poly.gCoords, static_cast<unsigned>(b2));
          for (const mpq_class& sigma : sigmas) {
            const mpq_class sf = noise.onF ? sigma : mpq_class(0);
            Q phi(2 * n, 2 * n);
            phi.setBlock(0, 0, a + (1 + sf) * jf - bk);
            phi.setBlock(0, n, bk);
            phi.setBlock(n, 0, sf * jf - sigma * lg);
            phi.setBlock(n, n, observer);
            LoopVertex v{phi, {}};
            for (const std::string& part : {labelOf("a_c", poly.fCoords, static_cast<unsigned>(ac)),
                                            labelOf("a_o", poly.fCoords, static_cast<unsigned>(ao)),
                                            labelOf("b", poly.gCoords, static_cast<unsigned>(b)),
                                            noisy ? labelOf("b''", poly.gCoords, static_cast<unsigned>(b2)) : std::string(),
                                            noisy ? "sigma=" + std::to_string(sigma.get_d()) : std::string()})
              if (!part.empty()) v.label += (v.label.empty() ? "" : " ") + part;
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
