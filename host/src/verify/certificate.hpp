// Certificates checked without the solver: every vertex block is rebuilt in the original
// coordinates from the gains and Lyapunov matrices, in exact rational arithmetic, and its
// sign is proven by an exact LDL^T. Nothing here trusts a floating-point eigenvalue.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "polytope/polytope.hpp"

namespace obsctl::verify {

// How one sign check of a certificate ended, worst last. The LDL^T is exact, so NotDefinite
// proves the claim false for these matrices; ThinMargin proves it true, only without the
// relative margin the spec asks for (verify_margin).
enum class CheckResult {
  Proven,       // definite, with at least the required relative margin
  ThinMargin,   // proven definite, but its proven relative margin is below the required one
  NotDefinite,  // proven not definite (a vertex block not < 0, Pc or P0 not > 0, not symmetric)
};

struct VertexReport {
  // Polytope coordinate values of this vertex, e.g. {"a_c df4/dx3", -3.33}.
  std::vector<std::pair<std::string, double>> parameters;
  std::string label;              // "a_c=-3.33 a_o=3.33 b=-2"
  double largestEigenvalue = 0.0;  // of the block that must be negative definite (estimate)
  double margin = -1.0;            // proven: block <= -margin I; negative when not proven
  double relativeMargin = -1.0;    // margin / ||block||_F
  double size = 0.0;               // ||block||_F (estimate): the scale the margin is relative to
  CheckResult result = CheckResult::NotDefinite;
  bool ok() const { return result == CheckResult::Proven; }
};

struct Certificate {
  std::string claim;  // what is being proven, one line
  bool certified = false;
  // The worst result over every check (Pc, P0, M+ - M, each vertex): Proven exactly when
  // certified; ThinMargin when every failure is a vertex proven definite but too thin.
  CheckResult worst = CheckResult::NotDefinite;
  std::vector<VertexReport> vertices;
  double minMargin = 0.0;
  double minRelativeMargin = 0.0;
  std::vector<std::string> failures;  // one line each: what failed and where
};

struct CostTerms {
  Eigen::MatrixXd M;      // the user's weight
  Eigen::MatrixXd Mplus;  // the weight the bound is for; must satisfy Mplus >= M
  double mu = 0.0;
};

// The whole claim: with u = -K xhat, V = x^T Pc x + e^T P0 e satisfies
// dV/dt + [x;u]^T M+ [x;u] + 2 mu V < 0 at every vertex (a_c, a_o, b), so
// J(M) <= J(M+) <= V(0).
Certificate certifyAugmented(const Polytope& poly, const CostTerms& cost, const Eigen::MatrixXd& K,
                             const Eigen::MatrixXd& L, const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& P0,
                             double requiredRelativeMargin);

// State feedback alone: He(Pc (A(a_c) - B K)) + [I; -K]^T M+ [I; -K] + 2 mu Pc < 0.
Certificate certifyController(const Polytope& poly, const CostTerms& cost, const Eigen::MatrixXd& K,
                              const Eigen::MatrixXd& Pc, double requiredRelativeMargin);

// Estimation error alone: He(P0 (A(a_o) - L G(b))) + 2 mu P0 < 0.
Certificate certifyObserver(const Polytope& poly, double mu, const Eigen::MatrixXd& L, const Eigen::MatrixXd& P0,
                            double requiredRelativeMargin);

// Spectral abscissa (max real part of the eigenvalues) of each vertex's closed-loop
// matrix. One unstable vertex proves that no common quadratic certificate exists.
struct VertexModes {
  std::string label;
  double spectralAbscissa = 0.0;
};
std::vector<VertexModes> controllerModes(const Polytope& poly, const Eigen::MatrixXd& K);
std::vector<VertexModes> observerModes(const Polytope& poly, const Eigen::MatrixXd& L);

// "b=-2" style labels shared by every report.
std::string vertexLabel(const std::string& prefix, const std::vector<PolytopeCoordinate>& coords, unsigned mask);

}  // namespace obsctl::verify
