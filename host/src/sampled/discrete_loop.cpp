#include "sampled/discrete_loop.hpp"

#include "verify/vertex_check.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace obsctl::sampled {
namespace {

using Q = RationalMatrix;

// 1 / rate exactly: rate is a double, so an exact rational too.
mpq_class stepOf(double rateHz) {
  if (!(rateHz > 0.0) || !std::isfinite(rateHz)) throw std::invalid_argument("sampled: rate must be positive and finite");
  mpq_class h = 1 / mpq_class(rateHz);
  h.canonicalize();
  return h;
}

std::vector<mpq_class> values(const std::vector<StepCoordinate>& coords, unsigned mask) {
  std::vector<mpq_class> v;
  for (std::size_t k = 0; k < coords.size(); ++k) v.push_back(((mask >> k) & 1u) ? coords[k].hi : coords[k].lo);
  return v;
}

Q withCoordinates(Q base, const std::vector<StepCoordinate>& coords, unsigned mask) {
  const std::vector<mpq_class> v = values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) base(coords[k].row, coords[k].col) += v[k];
  return base;
}

// Values of f coordinates are shown as slopes (divided by h), like the continuous labels.
std::string label(const std::string& prefix, const std::vector<StepCoordinate>& coords, unsigned mask, const mpq_class& h) {
  std::string s;
  const std::vector<mpq_class> v = values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k) {
    s += (s.empty() ? "" : " ") + prefix;
    if (coords.size() > 1) s += "(" + coords[k].label + ")";
    s += "=" + shortNumber(mpq_class(h == 0 ? v[k] : v[k] / h).get_d());
  }
  return s;
}

void addParameters(DiscreteVertex& vtx, const std::string& prefix, const std::vector<StepCoordinate>& coords,
                   unsigned mask, const mpq_class& h) {
  const std::vector<mpq_class> v = values(coords, mask);
  for (std::size_t k = 0; k < v.size(); ++k)
    vtx.parameters.emplace_back(prefix + " " + coords[k].label, mpq_class(h == 0 ? v[k] : v[k] / h).get_d());
}

}  // namespace

DiscreteModel idealModel(const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, double rateHz) {
  DiscreteModel m;
  m.h = stepOf(rateHz);
  const int n = static_cast<int>(poly.A.rows());
  m.Ax = Q::identity(n) + m.h * Q::fromDouble(poly.A);
  m.hB = m.h * Q::fromDouble(poly.B);
  m.K = Q::fromDouble(K);
  m.hL = m.h * Q::fromDouble(L);
  m.C = Q::fromDouble(poly.C);
  for (const PolytopeCoordinate& c : poly.fCoords)
    m.f.push_back({c.row, c.col, m.h * mpq_class(c.lo), m.h * mpq_class(c.hi), c.label()});
  for (const PolytopeCoordinate& c : poly.gCoords)
    m.g.push_back({c.row, c.col, mpq_class(c.lo), mpq_class(c.hi), c.label()});
  return m;
}

RationalMatrix augmentedStep(const DiscreteModel& model, unsigned ac, unsigned ao, unsigned b) {
  const int n = model.n();
  const Q bk = model.hB * model.K;
  Q step(2 * n, 2 * n);
  step.setBlock(0, 0, withCoordinates(model.Ax, model.f, ac) - bk);
  step.setBlock(0, n, bk);
  step.setBlock(n, n, withCoordinates(model.Ax, model.f, ao) - model.hL * withCoordinates(model.C, model.g, b));
  return step;
}

RationalMatrix stepCostWeight(const DiscreteModel& model, const Eigen::MatrixXd& Mplus) {
  const int n = model.n();
  const int m = model.K.rows();
  Q t(n + m, 2 * n);  // [x; u] = T [x; e] for u = -K xhat = -K x + K e
  t.setBlock(0, 0, Q::identity(n));
  t.setBlock(n, 0, Q(m, n) - model.K);
  t.setBlock(n, n, model.K);
  return model.h * (t.transpose() * Q::fromDouble(Mplus) * t);
}

DiscreteLoop augmentedLoop(const DiscreteModel& model, const Eigen::MatrixXd& Mplus, const Eigen::VectorXd& z0) {
  DiscreteLoop loop;
  loop.dimension = 2 * model.n();
  loop.h = model.h;
  loop.costWeight = stepCostWeight(model, Mplus);
  loop.z0 = z0;
  const unsigned fCount = 1u << model.f.size();
  const unsigned gCount = 1u << model.g.size();
  for (unsigned ac = 0; ac < fCount; ++ac)
    for (unsigned ao = 0; ao < fCount; ++ao)
      for (unsigned b = 0; b < gCount; ++b) {
        DiscreteVertex v;
        for (const std::string& part : {label("a_c", model.f, ac, model.h), label("a_o", model.f, ao, model.h), label("b", model.g, b, 0)})
          if (!part.empty()) v.label += (v.label.empty() ? "" : " ") + part;
        if (v.label.empty()) v.label = "(single vertex)";
        addParameters(v, "a_c", model.f, ac, model.h);
        addParameters(v, "a_o", model.f, ao, model.h);
        addParameters(v, "b", model.g, b, 0);
        v.step = augmentedStep(model, ac, ao, b);
        loop.vertices.push_back(std::move(v));
      }
  return loop;
}

}  // namespace obsctl::sampled
