// Builds an SdpProblem from LMIs written as ordinary matrix code.
//
// Each constraint is given as a function from the decision vector y to a symmetric
// matrix, affine in y. The builder recovers the solver's data by evaluating it at y = 0
// and at each unit vector (F_i = G(e_i) - G(0)), so the LMI is written once, in the
// same notation as docs/method.md, instead of being expanded by hand into coefficient lists.
#pragma once

#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "solver/sdp.hpp"

namespace obsctl::lmi {

struct SymmetricVar {
  int offset = 0;
  int n = 0;
};
struct MatrixVar {
  int offset = 0;
  int rows = 0;
  int cols = 0;
};
struct ScalarVar {
  int offset = 0;
};

class Variables {
 public:
  SymmetricVar symmetric(int n);
  MatrixVar matrix(int rows, int cols);
  ScalarVar scalar();
  int count() const { return count_; }

  static Eigen::MatrixXd value(const Eigen::VectorXd& y, SymmetricVar v);
  static Eigen::MatrixXd value(const Eigen::VectorXd& y, MatrixVar v);
  static double value(const Eigen::VectorXd& y, ScalarVar v) { return y(v.offset); }

 private:
  int count_ = 0;
};

using AffineMatrix = std::function<Eigen::MatrixXd(const Eigen::VectorXd& y)>;
using AffineScalar = std::function<double(const Eigen::VectorXd& y)>;

class LmiBuilder {
 public:
  explicit LmiBuilder(const Variables& variables) : numVariables_(variables.count()) {}

  void requireNegativeDefinite(const AffineMatrix& g, double eps);  // G(y) <= -eps I
  void requirePositiveDefinite(const AffineMatrix& g, double eps);  // G(y) >= eps I
  void minimise(const AffineScalar& objective);

  const solver::SdpProblem& problem() const { return problem_; }

 private:
  void add(const AffineMatrix& g, double sign, double eps);
  int numVariables_;
  solver::SdpProblem problem_;
};

}  // namespace obsctl::lmi
