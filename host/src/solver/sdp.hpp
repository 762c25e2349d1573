// A semidefinite program in the LMI ("dual") form, and the solver interface.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

namespace obsctl::solver {

// One LMI block: F(y) = constant + sum_i y_i * coefficient_i  must be positive semidefinite.
// Every matrix is symmetric and size x size; coefficients lists only the variables that
// appear in this block.
struct LmiBlock {
  int size = 0;
  Eigen::MatrixXd constant;
  std::vector<std::pair<int, Eigen::SparseMatrix<double>>> coefficients;
};

// minimise objective^T y  subject to  F_b(y) >= 0 for every block b.
struct SdpProblem {
  int numVariables = 0;
  Eigen::VectorXd objective;
  std::vector<LmiBlock> blocks;
};

enum class SdpStatus {
  Optimal,           // solved to the requested tolerances
  NearOptimal,       // CSDP "partial success": usable but less accurate
  Infeasible,        // the solver claims the LMI set is empty; X holds its certificate, proven
                     // only when SdpResult::infeasibilityProven
  Unbounded,         // the objective is unbounded below on the LMI set
  MaxIterations,
  NumericalFailure,  // stuck, lack of progress, singular or NaN: no conclusion
  Crashed,           // the solver process died or called exit(): no conclusion
};
std::string toString(SdpStatus status);

struct SdpOptions {
  bool verbose = false;  // forward the solver's own output to stderr
  int maxIterations = 100;
  double tolerance = 1e-8;  // relative primal/dual feasibility and gap
  // Check a claimed certificate of infeasibility exactly (solver/infeasibility_certificate.hpp)
  // and set SdpResult::infeasibilityProven; the check costs up to about a second per claim on
  // the sweep's problems. Off: the claim is left unproven and says it was not checked.
  bool checkInfeasibility = true;
};

struct SdpResult {
  SdpStatus status = SdpStatus::NumericalFailure;
  int solverCode = -1;  // the backend's own return code
  Eigen::VectorXd y;    // the LMI variables (valid for Optimal and NearOptimal; for
                        // MaxIterations/NumericalFailure the best iterate, no conclusion)
  // In CSDP's naming, where the LMI problem is the dual: dualObjective = c^T y (what is
  // minimised), primalObjective = -tr(F0 X) for CSDP's primal X (a lower bound on c^T y
  // when X is primal feasible). Set together with y.
  double primalObjective = 0.0;
  double dualObjective = 0.0;
  // CSDP's primal matrix X and dual slack Z = F(y), one per block of the problem (in its
  // order), as CSDP returned them: for Infeasible, X is CSDP's certificate (X >= 0,
  // tr(F_i X) = 0, tr(F0 X) < 0, each up to CSDP's tolerances). Empty after a crash or
  // when no CSDP run produced them.
  std::vector<Eigen::MatrixXd> X, Z;
  // Infeasible only: whether CSDP's certificate survived the exact check
  // (solver/infeasibility_certificate.hpp), and that check's one-line account. A claim of
  // infeasibility that is not proven says nothing about feasibility.
  bool infeasibilityProven = false;
  std::string certificateCheck;
  int iterations = 0;
  double seconds = 0.0;
  std::string message;  // one line, for reports
};

class SdpSolver {
 public:
  virtual ~SdpSolver() = default;
  virtual std::string name() const = 0;
  // Throws std::invalid_argument for malformed input (sizes, indices, asymmetry, non-finite
  // data, an empty problem); every solver outcome, including a crash, is a status.
  virtual SdpResult solve(const SdpProblem& problem, const SdpOptions& options) const = 0;
};

std::unique_ptr<SdpSolver> makeCsdpSolver();

// Another solver, counting its solves (for the benchmarks' per-phase figures).
class CountingSolver : public SdpSolver {
 public:
  explicit CountingSolver(const SdpSolver& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  SdpResult solve(const SdpProblem& problem, const SdpOptions& options) const override {
    ++solves_;
    return inner_.solve(problem, options);
  }
  int solves() const { return solves_; }

 private:
  const SdpSolver& inner_;
  mutable int solves_ = 0;
};

}  // namespace obsctl::solver
