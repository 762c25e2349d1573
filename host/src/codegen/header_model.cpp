#include "codegen/header_model.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "codegen/header_writer.hpp"

namespace obsctl::codegen {
namespace {

using sampled::RationalMatrix;
using sampled::StepCoordinate;

// The value of floatLiteral(v) as the C compiler reads it.
mpq_class headerFloat(double v) { return mpq_class(static_cast<double>(std::strtof(floatLiteral(v).c_str(), nullptr))); }

// The value of a constant that symbolic toC prints ("%.9g" of the double, then 'f').
mpq_class printedFloat(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return mpq_class(static_cast<double>(std::strtof(buf, nullptr)));
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

// Counts how the header's M differs from the double one: rounded and dropped entries.
void compare(const std::string& what, const RationalMatrix& exact, const RationalMatrix& header,
             std::vector<std::string>& out) {
  int rounded = 0, dropped = 0, nonzero = 0;
  double worst = 0.0;
  for (int r = 0; r < header.rows(); ++r)
    for (int c = 0; c < header.cols(); ++c) {
      const mpq_class& e = exact(r, c);
      if (e == 0) continue;
      ++nonzero;
      if (header(r, c) == 0) {
        ++dropped;
      } else if (header(r, c) != e) {
        ++rounded;
        worst = std::max(worst, std::fabs(mpq_class((header(r, c) - e) / e).get_d()));
      }
    }
  if (rounded == 0 && dropped == 0) return;
  std::string line = what + ": ";
  if (rounded) line += std::to_string(rounded) + " of " + std::to_string(nonzero) + " entries rounded to float (largest relative change " + number(worst) + ")";
  if (dropped) line += std::string(rounded ? ", " : "") + std::to_string(dropped) + " below 2^-24 of the largest entry left out";
  out.push_back(line);
}

// Slope bounds of expression e (over x1..xn, u...) in variable col, from its sine terms with
// the constants as printed: c v gives c, c sin(a v) and c cos(a v) give [-|c a|, |c a|].
// False when e is not a sum of such terms.
bool slopes(const symbolic::Expression& e, int n, Eigen::Index col, mpq_class& lo, mpq_class& hi, mpq_class& constant,
            bool& varying) {
  const auto terms = e.sineTerms();
  if (!terms) return false;
  lo = hi = constant = 0;
  varying = false;
  for (const symbolic::SineTerm& t : *terms) {
    if (static_cast<Eigen::Index>(t.variable) != col || static_cast<int>(t.variable) >= n) continue;
    const mpq_class c = printedFloat(t.coefficient);
    if (t.kind == symbolic::SineTerm::Kind::Linear) {
      constant += c;
    } else {
      mpq_class s = c * printedFloat(t.frequency);
      if (s < 0) s = -s;
      lo -= s;
      hi += s;
      varying = true;
    }
  }
  return true;
}

}  // namespace

HeaderModel floatHeaderModel(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L) {
  HeaderModel out;
  sampled::DiscreteModel& m = out.model;
  const int n = spec.n(), mm = spec.m(), p = spec.p();
  const double dt = 1.0 / spec.firmware.rateHz;
  m.h = 1 / mpq_class(spec.firmware.rateHz);
  m.h.canonicalize();

  // Ax: 1 + dt a_ii and dt a_ij as literals (eulerRow), a left-out diagonal leaves 1.
  m.Ax = RationalMatrix::identity(n);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < n; ++c)
      if (keptInHotPath(spec.A, i, c)) m.Ax(i, c) = i == c ? headerFloat(1.0 + dt * spec.A(i, c)) : headerFloat(dt * spec.A(i, c));
  m.hB = RationalMatrix(n, mm);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < mm; ++c)
      if (keptInHotPath(spec.B, i, c)) m.hB(i, c) = headerFloat(dt * spec.B(i, c));
  // u = sum (-K) xhat as literals: the literal of -k is minus that of k.
  m.K = RationalMatrix(mm, n);
  for (int j = 0; j < mm; ++j)
    for (int c = 0; c < n; ++c)
      if (keptInHotPath(K, j, c)) m.K(j, c) = -headerFloat(-K(j, c));
  m.hL = RationalMatrix(n, p);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < p; ++c)
      if (keptInHotPath(L, i, c)) m.hL(i, c) = headerFloat(dt * L(i, c));

  // f: dt f_i as the header prints it; its constant slopes join Ax, varying ones are
  // coordinates (h folded in, as DiscreteModel wants).
  const mpq_class hq = m.h;
  for (const PolytopeCoordinate& coord : poly.fCoords) {
    mpq_class lo, hi, constant;
    bool varying = false;
    const auto& text = spec.fText[static_cast<std::size_t>(coord.row)];
    if (slopes(dtTimesExpression(spec, text), n, coord.col, lo, hi, constant, varying) && !poly.regional) {
      m.f.push_back({coord.row, coord.col, lo + constant, hi + constant, coord.label()});
    } else {
      m.f.push_back({coord.row, coord.col, hq * mpq_class(coord.lo), hq * mpq_class(coord.hi), coord.label()});
      out.approximations.push_back("plant.f[" + std::to_string(coord.row + 1) + "] slope " + coord.label() +
                                   ": the polytope's bound times h, not the header's literals");
    }
  }
  // Constant entries of df/dx (folded into poly.A) stay in f in the header.
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < n; ++c) {
      const double folded = poly.A(i, c) - spec.A(i, c);
      if (folded == 0.0) continue;
      mpq_class lo, hi, constant;
      bool varying = false;
      if (slopes(dtTimesExpression(spec, spec.fText[static_cast<std::size_t>(i)]), n, c, lo, hi, constant, varying) && !varying) {
        m.Ax(i, c) += constant;
      } else {
        m.Ax(i, c) += hq * (mpq_class(poly.A(i, c)) - mpq_class(spec.A(i, c)));
        out.approximations.push_back("plant.f[" + std::to_string(i + 1) + "] constant slope in x" + std::to_string(c + 1) +
                                     ": the spec's value times h, not the header's literal");
      }
    }

  // g: obsctl_model_g prints g itself; constant slopes in C, varying ones coordinates.
  m.C = RationalMatrix::fromDouble(poly.C);
  for (const PolytopeCoordinate& coord : poly.gCoords) {
    mpq_class lo, hi, constant;
    bool varying = false;
    if (slopes(spec.g[static_cast<std::size_t>(coord.row)], n, coord.col, lo, hi, constant, varying) && !poly.regional) {
      m.g.push_back({coord.row, coord.col, lo + constant, hi + constant, coord.label()});
    } else {
      m.g.push_back({coord.row, coord.col, mpq_class(coord.lo), mpq_class(coord.hi), coord.label()});
      out.approximations.push_back("plant.g[" + std::to_string(coord.row + 1) + "] slope " + coord.label() +
                                   ": the polytope's bound, not the header's literals");
    }
  }
  for (int r = 0; r < p; ++r)
    for (int c = 0; c < n; ++c) {
      if (poly.C(r, c) == 0.0) continue;
      mpq_class lo, hi, constant;
      bool varying = false;
      if (slopes(spec.g[static_cast<std::size_t>(r)], n, c, lo, hi, constant, varying) && !varying)
        m.C(r, c) = constant;
      else
        out.approximations.push_back("plant.g[" + std::to_string(r + 1) + "] constant slope in x" + std::to_string(c + 1) +
                                     ": the spec's value, not the header's literal");
    }

  // What differs from the solve's doubles.
  const sampled::DiscreteModel ideal = sampled::idealModel(poly, K, L, spec.firmware.rateHz);
  if (mpq_class(static_cast<double>(std::strtof(floatLiteral(dt).c_str(), nullptr))) != m.h)
    out.differences.push_back("dt: the header's OBSCTL_DT is the float " + floatLiteral(dt) +
                              " (the step itself folds dt into each constant, as below)");
  compare("K", ideal.K, m.K, out.differences);
  compare("dt L", ideal.hL, m.hL, out.differences);
  compare("dt B", ideal.hB, m.hB, out.differences);
  compare("I + dt A", ideal.Ax, m.Ax, out.differences);
  for (std::size_t k = 0; k < m.f.size() && k < ideal.f.size(); ++k)
    if (m.f[k].lo != ideal.f[k].lo || m.f[k].hi != ideal.f[k].hi)
      out.differences.push_back("dt f slope " + m.f[k].label + ": [" + number(m.f[k].lo.get_d()) + ", " + number(m.f[k].hi.get_d()) +
                                "] from the header's literals, against dt times the polytope's [" + number(ideal.f[k].lo.get_d()) +
                                ", " + number(ideal.f[k].hi.get_d()) + "]");
  return out;
}

}  // namespace obsctl::codegen
