#include "codegen/hot_path.hpp"

#include <string>

#include "codegen/header_writer.hpp"

namespace obsctl::codegen {
namespace {

using symbolic::CExpr;

// The 16 MHz AVR cannot afford dense products at 1 kHz (docs/method.md, Target hardware), so
// the header spells each product out: dt folded into the constants (one rounding of dt*a in
// double, then to float), zero and sub-resolution entries left out (keptInHotPath), the
// diagonal folded into 1 + dt a_ii.

CExpr var(const std::string& name, int index, int slot) {
  return CExpr::variable(name + "[" + std::to_string(index) + "]", slot);
}

// "(c * name[j])"
CExpr product(double c, const CExpr& v) { return (CExpr::floatLiteral(floatLiteral(c)) * v).parenthesised(); }

// "a + b + c", or nothing for no terms.
std::optional<CExpr> sum(const std::vector<CExpr>& terms) {
  if (terms.empty()) return std::nullopt;
  CExpr s = terms.front();
  for (std::size_t i = 1; i < terms.size(); ++i) s = s + terms[i];
  return s;
}

// Every kept entry of row r of M, scaled by s, times the variables of `vars`.
void addProducts(std::vector<CExpr>& terms, const Eigen::MatrixXd& M, Eigen::Index r, double s,
                 const std::vector<CExpr>& vars) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    if (keptInHotPath(M, r, c)) terms.push_back(product(s * M(r, c), vars[static_cast<std::size_t>(c)]));
}

bool rowKept(const Eigen::MatrixXd& M, Eigen::Index r) {
  for (Eigen::Index c = 0; c < M.cols(); ++c)
    if (keptInHotPath(M, r, c)) return true;
  return false;
}

// One Euler row, v + dt (A v)_i + extra: the diagonal folds into (1 + dt a_ii) v_i, which
// saves the AVR an addition per row (~130 cycles) for one rounding of 1 + dt a_ii.
CExpr eulerRow(const Eigen::MatrixXd& A, Eigen::Index i, double dt, const std::vector<CExpr>& v,
               const std::vector<CExpr>& extra) {
  std::vector<CExpr> t;
  const bool diag = keptInHotPath(A, i, i);
  for (Eigen::Index c = 0; c < A.cols(); ++c) {
    if (c == i && diag)
      t.push_back(product(1.0 + dt * A(i, c), v[static_cast<std::size_t>(c)]));
    else if (keptInHotPath(A, i, c))
      t.push_back(product(dt * A(i, c), v[static_cast<std::size_t>(c)]));
  }
  t.insert(t.end(), extra.begin(), extra.end());
  const CExpr& self = v[static_cast<std::size_t>(i)];
  if (diag) return *sum(t);
  return t.empty() ? self : self + sum(t)->parenthesised();
}

bool isZero(const symbolic::Expression& e) { return e.isConstant() && e.evaluate({}) == 0.0; }

}  // namespace

HotPath hotPath(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L) {
  const int n = spec.n(), m = spec.m(), p = spec.p();
  const double dt = 1.0 / spec.firmware.rateHz;
  HotPath h{HotSlots{n, m, p}, {}, {}, {}, {}, {}, {}};
  const HotSlots& s = h.slots;
  std::vector<CExpr> x, xhat, u, e, xu, xhatU;
  for (int i = 0; i < n; ++i) {
    x.push_back(var("x", i, s.x(i)));
    xhat.push_back(var("xhat", i, s.xhat(i)));
  }
  for (int j = 0; j < m; ++j) u.push_back(var("u", j, s.u(j)));
  for (int j = 0; j < p; ++j) e.push_back(var("e", j, s.e(j)));
  xu = x;
  xu.insert(xu.end(), u.begin(), u.end());
  xhatU = xhat;
  xhatU.insert(xhatU.end(), u.begin(), u.end());

  for (int j = 0; j < m; ++j) {
    std::vector<CExpr> t;
    addProducts(t, K, j, -1.0, xhat);
    h.control.push_back(t.empty() ? CExpr::floatLiteral("0.0f") : *sum(t));
  }
  for (int i = 0; i < n; ++i) {
    std::vector<CExpr> t;
    addProducts(t, spec.B, i, dt, u);
    h.dtBu.push_back(sum(t));
  }
  const CExpr nf = CExpr::variable("nf", s.nf());
  // The plant integrates its own model ([plant.true]), the observer the design's.
  const Spec plant = plantModel(spec);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    std::vector<CExpr> t;
    const CExpr bu = var("bu", i, s.bu(i));
    if (rowKept(spec.B, i)) t.push_back(bu);
    if (!isZero(plant.f[k])) t.push_back((nf * dtTimesExpression(plant, spec.fText[k]).toCExpr(xu)).parenthesised());
    h.plant.push_back(eulerRow(plant.A, i, dt, x, t));
  }
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    std::vector<CExpr> t;
    if (rowKept(spec.B, i)) t.push_back(var("bu", i, s.bu(i)));
    if (!isZero(spec.f[k])) t.push_back(dtTimesExpression(spec, spec.fText[k]).toCExpr(xhatU));
    addProducts(t, L, i, dt, e);
    h.observer.push_back(eulerRow(spec.A, i, dt, xhat, t));
  }
  // obsctl_model_g spells its arguments x[i] and u[j] whichever state it is given.
  std::vector<CExpr> gx, gxhat;
  for (int i = 0; i < n; ++i) {
    gx.push_back(var("x", i, s.x(i)));
    gxhat.push_back(var("x", i, s.xhat(i)));
  }
  for (int j = 0; j < m; ++j) {
    gx.push_back(var("u", j, s.u(j)));
    gxhat.push_back(var("u", j, s.u(j)));
  }
  for (const symbolic::Expression& g : spec.g) {
    h.gOfX.push_back(g.toCExpr(gx));
    h.gOfXhat.push_back(g.toCExpr(gxhat));
  }
  return h;
}

}  // namespace obsctl::codegen
