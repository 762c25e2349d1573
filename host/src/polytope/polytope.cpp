#include "polytope/polytope.hpp"

#include <cmath>
#include <random>
#include <sstream>

#include "spec/input_error.hpp"
#include "spec/limits.hpp"
#include "util/text.hpp"

namespace obsctl {
namespace {

using symbolic::Interval;

// Points at which to look for a counterexample to a user bound: spread over several
// scales, because an unbounded state leaves no natural range to sample.
std::vector<std::vector<double>> probePoints(const Spec& spec, int count) {
  const std::size_t vars = static_cast<std::size_t>(spec.n() + spec.m());
  std::mt19937_64 rng(20160701);
  std::vector<std::vector<double>> points;
  points.emplace_back(vars, 0.0);
  const double scales[] = {1.0, 4.0, 30.0, 1e3};
  for (int k = 0; k < count; ++k) {
    std::vector<double> x(vars);
    for (std::size_t i = 0; i < vars; ++i) {
      if (spec.box && i < static_cast<std::size_t>(spec.n())) {
        std::uniform_real_distribution<double> in(spec.box->lo(static_cast<Eigen::Index>(i)),
                                                  spec.box->hi(static_cast<Eigen::Index>(i)));
        x[i] = in(rng);
      } else {
        std::uniform_real_distribution<double> in(-scales[k % 4], scales[k % 4]);
        x[i] = in(rng);
      }
    }
    points.push_back(std::move(x));
  }
  return points;
}

std::string pointText(const Spec& spec, const std::vector<double>& x) {
  std::string s;
  for (int i = 0; i < spec.n(); ++i) s += (i ? ", x" : "x") + std::to_string(i + 1) + " = " + shortNumber(x[static_cast<std::size_t>(i)]);
  return s;
}

const JacobianBound* findUserBound(const Spec& spec, char function, int row, int col, std::size_t& index) {
  for (std::size_t k = 0; k < spec.userBounds.size(); ++k) {
    const JacobianBound& b = spec.userBounds[k];
    if (b.function == function && b.row == row && b.col == col) {
      index = k;
      return &b;
    }
  }
  return nullptr;
}

void addFunction(const Spec& spec, char function, const std::vector<symbolic::Expression>& fun,
                 const std::vector<Interval>& box, Eigen::MatrixXd& constant,
                 std::vector<PolytopeCoordinate>& coords, std::vector<std::string>& warnings) {
  const int n = spec.n();
  const std::vector<std::vector<double>> probes = probePoints(spec, 4000);
  for (std::size_t i = 0; i < fun.size(); ++i) {
    for (int j = 0; j < n; ++j) {
      const symbolic::Expression d = fun[i].derivative(static_cast<std::size_t>(j));
      const std::string entry = std::string("d") + function + std::to_string(i + 1) + "/dx" + std::to_string(j + 1);
      const std::string field = std::string("plant.") + function + "[" + std::to_string(i + 1) + "]";
      std::size_t userIndex = 0;
      const JacobianBound* user = findUserBound(spec, function, static_cast<int>(i), j, userIndex);
      const double atOrigin = d.isConstant() ? d.evaluate(std::vector<double>(box.size(), 0.0)) : 0.0;
      const Interval computed = d.isConstant() ? Interval{atOrigin, atOrigin} : d.bound(box);
      if (computed.isPoint() && user == nullptr) {
        if (!(std::fabs(computed.lo) <= limits::kMaxMagnitude))
          throw InputError(spec.path, field, entry + " = " + shortNumber(computed.lo) + " is past the magnitude limit " +
                                                 shortNumber(limits::kMaxMagnitude));
        constant(static_cast<Eigen::Index>(i), j) += computed.lo;
        continue;
      }
      PolytopeCoordinate c;
      c.function = function;
      c.row = static_cast<int>(i);
      c.col = j;
      c.derivative = d.toString();
      if (user != nullptr) {
        const std::string userField = "plant.jacobian_bounds[" + std::to_string(userIndex + 1) + "]";
        for (const auto& x : probes) {
          const double v = d.evaluate(x);
          if (std::isfinite(v) && (v < user->lo || v > user->hi))
            throw InputError(spec.path, userField,
                             entry + " = " + c.derivative + " reaches " + shortNumber(v) + " at " + pointText(spec, x) +
                                 ", outside [" + shortNumber(user->lo) + ", " + shortNumber(user->hi) + "]");
        }
        if (!(user->lo <= computed.lo && computed.hi <= user->hi))
          warnings.push_back(userField + ": " + entry + " bound [" + shortNumber(user->lo) + ", " + shortNumber(user->hi) +
                             "] is narrower than the proven enclosure [" + shortNumber(computed.lo) + ", " +
                             shortNumber(computed.hi) + "]; no counterexample found, every claim relies on it");
        c.lo = user->lo;
        c.hi = user->hi;
        c.userGiven = true;
      } else {
        if (!computed.isFinite())
          throw InputError(spec.path, field,
                           entry + " = " + c.derivative + " has no finite " + (spec.box ? "bound on the box" : "global bound") +
                               " (enclosure [" + shortNumber(computed.lo) + ", " + shortNumber(computed.hi) +
                               "]); restrict the state with [plant.box] or give [[plant.jacobian_bounds]]");
        c.lo = computed.lo;
        c.hi = computed.hi;
      }
      // The same bound as the spec's own numbers: these entries go into the LMIs as they are.
      if (std::fabs(c.lo) > limits::kMaxMagnitude || std::fabs(c.hi) > limits::kMaxMagnitude)
        throw InputError(spec.path, user != nullptr ? "plant.jacobian_bounds[" + std::to_string(userIndex + 1) + "]" : field,
                         entry + " = " + c.derivative + " ranges over [" + shortNumber(c.lo) + ", " + shortNumber(c.hi) +
                             "], past the magnitude limit " + shortNumber(limits::kMaxMagnitude) +
                             (spec.box ? "; narrow [plant.box]" : "; restrict the state with [plant.box]"));
      if (c.lo == c.hi) {
        constant(static_cast<Eigen::Index>(i), j) += c.lo;
        continue;
      }
      coords.push_back(c);
    }
  }
}

}  // namespace

std::string PolytopeCoordinate::label() const {
  return std::string("d") + function + std::to_string(row + 1) + "/dx" + std::to_string(col + 1);
}

std::vector<double> Polytope::values(const std::vector<PolytopeCoordinate>& coords, unsigned mask) {
  std::vector<double> v;
  for (std::size_t k = 0; k < coords.size(); ++k) v.push_back(((mask >> k) & 1U) ? coords[k].hi : coords[k].lo);
  return v;
}

Eigen::MatrixXd Polytope::vertexA(unsigned mask) const {
  Eigen::MatrixXd out = A;
  const std::vector<double> v = values(fCoords, mask);
  for (std::size_t k = 0; k < fCoords.size(); ++k) out(fCoords[k].row, fCoords[k].col) += v[k];
  return out;
}

Eigen::MatrixXd Polytope::vertexG(unsigned mask) const {
  Eigen::MatrixXd out = C;
  const std::vector<double> v = values(gCoords, mask);
  for (std::size_t k = 0; k < gCoords.size(); ++k) out(gCoords[k].row, gCoords[k].col) += v[k];
  return out;
}

Polytope buildPolytope(const Spec& spec) {
  const int n = spec.n();
  const int m = spec.m();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Interval> box(static_cast<std::size_t>(n + m), Interval{-inf, inf});
  if (spec.box)
    for (int i = 0; i < n; ++i) box[static_cast<std::size_t>(i)] = Interval{spec.box->lo(i), spec.box->hi(i)};

  // Assumption 2: the controller's mean-value point lies between x and 0, so f(0) = 0.
  const std::vector<double> origin(static_cast<std::size_t>(n + m), 0.0);
  for (int i = 0; i < n; ++i) {
    const double f0 = spec.f[static_cast<std::size_t>(i)].evaluate(origin);
    if (f0 != 0.0)
      throw InputError(spec.path, "plant.f[" + std::to_string(i + 1) + "]",
                       "f(0) = " + shortNumber(f0) + ", but the controller's mean-value argument needs f(0) = 0; move the constant into the model's equilibrium");
  }

  Polytope poly;
  poly.A = spec.A;
  poly.B = spec.B;
  poly.C = Eigen::MatrixXd::Zero(spec.p(), n);
  poly.regional = spec.box.has_value();
  addFunction(spec, 'f', spec.f, box, poly.A, poly.fCoords, poly.warnings);
  addFunction(spec, 'g', spec.g, box, poly.C, poly.gCoords, poly.warnings);
  // Vertex enumeration pays 4^q 2^r blocks; the D-scaled relaxation pays a size linear in
  // q, so only a vertex count past the range of the masks (int) limits it.
  const std::size_t varying = poly.fCoords.size() + poly.gCoords.size();
  if (spec.design.relaxation == "vertices" && (poly.fCoords.size() > 10 || poly.gCoords.size() > 10))
    throw InputError(spec.path, "plant",
                     "more than 10 varying Jacobian entries in f or g: the vertex count would exceed 2^30 (design.relaxation = \"d-scaling\" does not enumerate them)");
  if (varying > 30)
    throw InputError(spec.path, "plant", "more than 30 varying Jacobian entries in f and g together");
  return poly;
}

}  // namespace obsctl
