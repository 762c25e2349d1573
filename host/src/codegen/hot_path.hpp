// The float step's hot path (obsctl_hot_* in obsctl_gains.h) and the model functions
// (obsctl_model_g), as C expressions: the header's text, and what the host's double build
// computes from it (symbolic/c_expr.hpp), from one construction. header_writer.cpp writes
// the text; double_loop.hpp runs the values.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <vector>

#include "spec/spec.hpp"
#include "symbolic/c_expr.hpp"

namespace obsctl::codegen {

// Where each signal of one step lives in the array a value reads (CExpr slots): x, xhat,
// u, y, e (the innovation), bu (dt B u), then nf (the noise factor on f).
struct HotSlots {
  int n, m, p;
  int x(int i) const { return i; }
  int xhat(int i) const { return n + i; }
  int u(int j) const { return 2 * n + j; }
  int y(int j) const { return 2 * n + m + j; }
  int e(int j) const { return 2 * n + m + p + j; }
  int bu(int i) const { return 2 * n + m + 2 * p + i; }
  int nf() const { return 3 * n + m + 2 * p; }
  int size() const { return 3 * n + m + 2 * p + 1; }
};

struct HotPath {
  HotSlots slots;
  std::vector<symbolic::CExpr> control;                   // u[j] = ...
  std::vector<std::optional<symbolic::CExpr>> dtBu;       // bu[i] = ... (rows of B kept)
  std::vector<symbolic::CExpr> plant;                     // obsctl_hot_euler_plant's out[i]
  std::vector<symbolic::CExpr> observer;                  // obsctl_hot_euler_observer's out[i]
  std::vector<symbolic::CExpr> gOfX, gOfXhat;             // obsctl_model_g(x, u) and (xhat, u)
};

HotPath hotPath(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L);

}  // namespace obsctl::codegen
