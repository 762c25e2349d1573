// The loop the firmware runs, as exact rational matrices: the clean Euler step
// z+ = Ad_v z, z = (x, e), at every vertex v of the polytope, and the per-step cost weight.
// docs/sampled-data.md says what a certificate of this loop covers and what it does not.
#pragma once

#include <Eigen/Dense>
#include <gmpxx.h>
#include <string>
#include <utility>
#include <vector>

#include "polytope/polytope.hpp"
#include "verify/exact.hpp"

namespace obsctl::sampled {

using verify::RationalMatrix;

// One varying entry of the step: for f, the increment's slope h df_row/dx_col lies in
// [lo, hi] (h folded in, as the firmware folds it); for g, dg_row/dx_col in [lo, hi].
struct StepCoordinate {
  int row = 0;
  int col = 0;
  mpq_class lo, hi;
  std::string label;  // "df4/dx3"
};

// What one Euler step multiplies, exactly (n states, m inputs, p outputs):
//   x+    = Ax x + hB u + h f(x),                    u = -K xhat
//   xhat+ = Ax xhat + hB u + h f(xhat) + hL (y - g(xhat, u))
// with Ax = I + h A (the constant part of the Jacobians folded in) and y = g(x, u).
// From the solve's doubles (idealModel) or from the constants the generated header
// really holds (headerModel, sampled/header_model.hpp).
struct DiscreteModel {
  mpq_class h;          // the step in seconds, for the cost weight (1 / rate_hz)
  RationalMatrix Ax;    // n x n
  RationalMatrix hB;    // n x m
  RationalMatrix K;     // m x n
  RationalMatrix hL;    // n x p
  RationalMatrix C;     // p x n, the constant part of dg/dx
  std::vector<StepCoordinate> f, g;
  int n() const { return Ax.rows(); }
};

// z+ = step z at one vertex. parameters are the polytope coordinates' values there, by
// name ("a_c df4/dx3"), for reports and gains.json.
struct DiscreteVertex {
  std::string label;  // "a_c=-0.00333 a_o=0.00333 b=-2"
  std::vector<std::pair<std::string, double>> parameters;
  RationalMatrix step;  // N x N
};

// A discrete-time loop to certify: any set of vertices (the polytope's, or more: extra
// coordinates such as noise enter as more vertices of the same shape), the per-step cost
// z^T costWeight z (costWeight >= 0) and the start z0 the cost bound is evaluated at.
struct DiscreteLoop {
  int dimension = 0;  // N: 2n for z = (x, e)
  mpq_class h;
  RationalMatrix costWeight;  // N x N: h T^T M+ T for the cost sum_k h [x;u]^T M+ [x;u]
  std::vector<DiscreteVertex> vertices;
  Eigen::VectorXd z0;  // (x0, x0 - xhat0)
};

// The model with the solve's gains and the spec's data taken as exact (no header
// rounding): h = 1 / rateHz exactly, f slopes h [lo, hi] of the polytope.
DiscreteModel idealModel(const Polytope& poly, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, double rateHz);

// Every vertex (a_c, a_o, b) of the augmented Euler loop,
//   Ad = [[Ax + Fc(a_c) - hB K, hB K], [0, Ax + Fo(a_o) - hL (C + G(b))]],
// with T = [[I, 0], [-K, K]] and costWeight = h T^T M+ T.
DiscreteLoop augmentedLoop(const DiscreteModel& model, const Eigen::MatrixXd& Mplus, const Eigen::VectorXd& z0);

// The step matrix of one vertex, the controller coordinates chosen by mask ac, the
// observer's by ao and the output's by b (bit k: hi of coordinate k): for callers that
// add coordinates of their own on top of these.
RationalMatrix augmentedStep(const DiscreteModel& model, unsigned ac, unsigned ao, unsigned b);

// h T^T M+ T for the model's K.
RationalMatrix stepCostWeight(const DiscreteModel& model, const Eigen::MatrixXd& Mplus);

}  // namespace obsctl::sampled
