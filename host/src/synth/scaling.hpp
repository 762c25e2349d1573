// Diagonal state scaling x = D xs and time scaling t = tau ts, applied before a solve
// when the data are badly conditioned; gains and certificates are mapped back and the
// certificate is always checked in the original coordinates.
#pragma once

#include <Eigen/Dense>

#include "polytope/polytope.hpp"

namespace obsctl::synth {

// Everything the two LMI steps need, in the coordinates the solver sees.
struct DesignData {
  Polytope poly;
  Eigen::MatrixXd Mplus;
  Eigen::VectorXd x0, e0;
  double mu = 0.0;
  double maxGainK = 0.0;
  double maxGainL = 0.0;
  double eps = 0.0;
  // Strictness in the ORIGINAL coordinates: every vertex block, mapped back, must be
  // <= -margin I. The exact check asks for a margin relative to the original block, and a
  // solver-coordinate eps maps back through D^-1 (.) D^-1 / tau to something arbitrarily
  // small; so the solver is given "block_s + margin diag(metric) <= 0" with
  // metric = tau d.^2, which is exactly "original block <= -margin I" (block_o = block_s
  // mapped back). metric is all ones in unscaled data.
  double margin = 0.0;
  Eigen::VectorXd metric;
};

struct Scaling {
  Eigen::VectorXd d;  // D = diag(d), powers of two so that scaling itself is exact
  double tau = 1.0;   // a power of two
  bool isIdentity() const;
  // max/min over the entries of |A| and the polytope's extremes: large means badly conditioned
  static double spread(const Polytope& poly);
  static Scaling balance(const Polytope& poly);

  DesignData apply(const DesignData& original) const;
  Eigen::MatrixXd gainKBack(const Eigen::MatrixXd& ks) const;       // K = Ks D^-1
  Eigen::MatrixXd gainLBack(const Eigen::MatrixXd& ls) const;       // L = D Ls / tau
  Eigen::MatrixXd lyapunovBack(const Eigen::MatrixXd& ps) const;    // P = D^-1 Ps D^-1
  Eigen::MatrixXd gainKForward(const Eigen::MatrixXd& k) const;     // Ks = K D
  Eigen::MatrixXd gainLForward(const Eigen::MatrixXd& l) const;     // Ls = tau D^-1 L
};

}  // namespace obsctl::synth
