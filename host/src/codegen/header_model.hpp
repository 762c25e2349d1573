// The constants the generated header's float step really multiplies by, as exact
// rationals: K, dt L, dt B, 1 + dt a_ii and dt a_ij rounded to float literals, the entries
// below 2^-24 of their matrix's largest left out (keptInHotPath), and the f and g
// constants as the header prints them (the step's Jacobian bounds from those). The
// sampled-data certificate is proven for these (sampled/discrete_loop.hpp).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "polytope/polytope.hpp"
#include "sampled/discrete_loop.hpp"
#include "spec/spec.hpp"

namespace obsctl::codegen {

struct HeaderModel {
  sampled::DiscreteModel model;
  // One line per way the header's constants differ from the solve's doubles ("K: 4 of 4
  // entries rounded to float, largest relative change 2.1e-08"); empty when none differ.
  std::vector<std::string> differences;
  // What the model could not take from the header and took from the spec instead (an f
  // or g that is not a sum of c*v, c*sin(a*v), c*cos(a*v)): then not exactly the header's.
  std::vector<std::string> approximations;
};

// The float step's constants (header_writer.cpp's hot path) at the spec's rate.
HeaderModel floatHeaderModel(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L);

}  // namespace obsctl::codegen
