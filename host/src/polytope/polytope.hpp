// Jacobian bounds of f and g (Assumption 1 of the paper) turned into a polytope of
// matrices: constant entries fold into A or C, varying entries become coordinates.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "spec/spec.hpp"

namespace obsctl {

// One varying Jacobian entry d fun_row / d x_col with lo <= entry <= hi everywhere the
// claim holds (all of R^n, or the spec's box).
struct PolytopeCoordinate {
  char function = 'f';
  int row = 0;
  int col = 0;
  double lo = 0.0;
  double hi = 0.0;
  std::string derivative;  // the symbolic derivative, for reports
  bool userGiven = false;  // the bound is the user's, not computed
  std::string label() const;  // "df4/dx3"
};

struct Polytope {
  Eigen::MatrixXd A;  // plant A plus the constant entries of df/dx
  Eigen::MatrixXd B;
  Eigen::MatrixXd C;  // the constant entries of dg/dx (p x n); varying entries are 0 here
  std::vector<PolytopeCoordinate> fCoords;
  std::vector<PolytopeCoordinate> gCoords;
  bool regional = false;  // bounds hold on the spec's box only
  std::vector<std::string> warnings;

  // Vertex "mask": bit k picks hi (1) or lo (0) of coordinate k.
  int fVertexCount() const { return 1 << fCoords.size(); }
  int gVertexCount() const { return 1 << gCoords.size(); }
  Eigen::MatrixXd vertexA(unsigned mask) const;
  Eigen::MatrixXd vertexG(unsigned mask) const;
  static std::vector<double> values(const std::vector<PolytopeCoordinate>& coords, unsigned mask);
};

// Throws InputError: an unbounded entry, f(0) != 0, or a user bound shown too narrow.
Polytope buildPolytope(const Spec& spec);

}  // namespace obsctl
