// The two LMI steps of docs/method.md: step 1 gives K, step 2 (K fixed) gives L and
// the Lyapunov matrices of the augmented system [x; e].
#pragma once

#include <Eigen/Dense>
#include <string>

#include "polytope/polytope.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "synth/cost_weight.hpp"
#include "synth/scaling.hpp"

namespace obsctl::synth {

struct StepOutcome {
  solver::SdpResult solve;
  bool scaled = false;
  bool ok() const {
    return solve.status == solver::SdpStatus::Optimal || solve.status == solver::SdpStatus::NearOptimal;
  }
};

// Step 1 in the given coordinates: K (and W^-1, the state-feedback Lyapunov matrix).
struct ControllerSolution {
  StepOutcome outcome;
  Eigen::MatrixXd K, W;
};
ControllerSolution solveController(const DesignData& data, const solver::SdpSolver& solver,
                                   const solver::SdpOptions& options);

// Step 2 in the given coordinates, for a fixed K.
struct ObserverSolution {
  StepOutcome outcome;
  Eigen::MatrixXd L, Pc, P0;
};
ObserverSolution solveObserver(const DesignData& data, const Eigen::MatrixXd& K, const solver::SdpSolver& solver,
                               const solver::SdpOptions& options);

// Step 2's LMI with K and L fixed, for Pc and P0: finds a certificate for given gains.
ObserverSolution findLyapunov(const DesignData& data, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              const solver::SdpSolver& solver, const solver::SdpOptions& options);

// Lyapunov matrices for given gains, each part alone (for audits of gains that come
// without a certificate): the state-feedback guaranteed-cost LMI for Pc, and the
// error-dynamics LMI for P0; each with the vertex blocks normalised to <= -I.
struct LyapunovSearch {
  StepOutcome outcome;
  Eigen::MatrixXd P;
};
LyapunovSearch findControllerLyapunov(const DesignData& data, const Eigen::MatrixXd& K, const solver::SdpSolver& solver,
                                      const solver::SdpOptions& options);
LyapunovSearch findObserverLyapunov(const DesignData& data, const Eigen::MatrixXd& L, const solver::SdpSolver& solver,
                                    const solver::SdpOptions& options);

// Margins each step's vertex blocks must have in the ORIGINAL coordinates ("<= -margin I",
// absolute), whatever scaling the solve uses; 0 = only the solver-coordinate strictness eps.
// designAndCertify sets them from the exact check's relative target (pipeline/design_run.hpp).
struct Margins {
  double controller = 0.0;  // step 1: the state-feedback block with Pc = W^-1
  double augmented = 0.0;   // step 2: the augmented block
  bool any() const { return controller > 0.0 || augmented > 0.0; }
};

struct Synthesis {
  Polytope poly;  // original coordinates
  CostWeight cost;
  Scaling scaling;
  bool scaled = false;
  std::string scalingReason;
  Margins margins;
  StepOutcome step1, step2;
  Eigen::MatrixXd K, L, Pc, P0;  // original coordinates
  Eigen::MatrixXd PcStateFeedback;  // W^-1 of step 1, original coordinates
  double costBound = 0.0;        // x0^T Pc x0 + e0^T P0 e0
  bool solved() const { return step1.ok() && step2.ok(); }
};

DesignData makeDesignData(const Spec& spec, const Polytope& poly, const CostWeight& cost);

// Runs both steps; with scaling "auto" it scales when the data are badly conditioned or
// when an unscaled step fails. Does not certify: see verify/certificate.hpp.
Synthesis synthesize(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                     const solver::SdpOptions& options, const Margins& margins = {});

// The design's Lyapunov matrices re-centred for its own gains (K, L unchanged): maximise
// the margin c of -size I <= block <= -c I in the original coordinates, where size is
// sizeFactor times the largest block of the current certificate (a factor > 1 lets the
// Lyapunov part outgrow the fixed cost term). Replaces PcStateFeedback (controller) and
// Pc, P0 and costBound (augmented) when the search succeeds; returns whether anything
// changed. The caller decides, by the exact check, whether the result is better. The
// re-centred V(0) stays within twice costBound (x0^T PcStateFeedback x0 likewise). With
// newL, step 2's L is solved for again in the same solve (K unchanged), the margin
// maximised under the same cost cap and the spec's bound on ||L||; design.L is replaced.
bool centreLyapunov(Synthesis& design, const Spec& spec, bool controller, bool augmented, double sizeFactor,
                    const solver::SdpSolver& solver, const solver::SdpOptions& options, std::string& note,
                    bool newL = false);

// An upper bound on the relative margin any certificate for the design's gains can have
// (K for the controller; K with L free for the augmented certificate), among those whose
// V(0) is at most a million times the design's and that meet the solve's strictness (P >= eps
// in solver coordinates) and, for L, its gain bound: the margin-maximising solve of
// centreLyapunov with that cost cap, its duality bound (CSDP's primal objective, valid to
// its feasibility tolerance) over size. The solve bounds ||block||_2 <= size, and the exact
// check's relative margin is against ||block||_F >= ||block||_2, so none exceeds it,
// whatever arithmetic finds it. Negative when the solve fails. A diagnostic: it tells a
// gain-limited thin certificate from a cost- or arithmetic-limited one.
double marginCeiling(const Synthesis& design, const Spec& spec, bool controller, const solver::SdpSolver& solver,
                     const solver::SdpOptions& options);

}  // namespace obsctl::synth
