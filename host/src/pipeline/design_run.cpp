#include "pipeline/design_run.hpp"

#include <algorithm>
#include <sstream>

#include "relax/relaxed_design.hpp"
#include "sampled/discrete_design.hpp"

namespace obsctl::pipeline {
namespace {

// Solves synthesize() ran: each step once, twice when the unscaled attempt failed.
int solvesOf(const synth::Synthesis& d) {
  const int once = d.step1.ok() ? 2 : 1;
  return d.scalingReason == "the unscaled solve failed" ? 2 * once : once;
}

void certify(DesignRun& run, const Spec& spec, const Polytope& poly) {
  const verify::CostTerms cost{run.design.cost.M, run.design.cost.Mplus, spec.design.decayRate};
  run.augmented = verify::certifyAugmented(poly, cost, run.design.K, run.design.L, run.design.Pc, run.design.P0,
                                           spec.design.verifyMargin);
  run.controller = verify::certifyController(poly, cost, run.design.K, run.design.PcStateFeedback,
                                             spec.design.verifyMargin);
}

// Certifies; when a certificate falls short, solves that step once more for the margin
// (synth::centreLyapunov): step 1 re-centres Pc for the same K, step 2 solves for Pc, P0
// and L again with the same K; both maximise the margin with the cost capped at twice the
// solve's V(0). Keeps, for each certificate, whichever candidate the exact check proves
// with the larger margin. So every step is solved at most twice.
void certifyOrCentre(DesignRun& run, const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                     const solver::SdpOptions& options) {
  certify(run, spec, poly);
  if (run.augmented.certified && run.controller.certified) return;
  const double before[2] = {run.controller.minRelativeMargin, run.augmented.minRelativeMargin};
  const bool redoController = !run.controller.certified, redoAugmented = !run.augmented.certified;
  DesignRun candidate = run;
  std::string note;
  const bool changed = synth::centreLyapunov(candidate.design, spec, redoController, redoAugmented, 1.0, solver, options, note, true);
  run.solves += (redoController ? 1 : 0) + (redoAugmented ? 1 : 0);
  if (changed) {
    certify(candidate, spec, poly);
    if (candidate.controller.minRelativeMargin > run.controller.minRelativeMargin) {
      run.design.PcStateFeedback = candidate.design.PcStateFeedback;
      run.controller = candidate.controller;
    }
    if (candidate.augmented.minRelativeMargin > run.augmented.minRelativeMargin) {
      run.design.L = candidate.design.L;
      run.design.Pc = candidate.design.Pc;
      run.design.P0 = candidate.design.P0;
      run.design.costBound = candidate.design.costBound;
      run.augmented = candidate.augmented;
    }
  }
  std::ostringstream line;
  line << "relative margins " << before[0] << " (state feedback) and " << before[1] << " (augmented) below verify_margin "
       << spec.design.verifyMargin << ": solved once more for the margin, cost at most twice the solve's V(0) ("
       << (redoController ? "Pc for the same K; " : "") << (redoAugmented ? "Pc, P0 and L for the same K; " : "") << note << "), now "
       << run.controller.minRelativeMargin << " and " << run.augmented.minRelativeMargin;
  run.notes.push_back(line.str());
}

}  // namespace

DesignRun designAndCertify(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                           const solver::SdpOptions& options) {
  const relax::Choice choice = relax::chooseRelaxation(spec, poly);
  if (choice.relaxation == "d-scaling") {
    DesignRun relaxed = relax::designRelaxed(spec, poly, solver, options);
    relaxed.relaxationReason = choice.reason;
    return relaxed;
  }
  DesignRun run;
  run.relaxationReason = choice.reason;
  run.strictnessUsed = spec.design.strictness;
  run.design = synth::synthesize(spec, poly, solver, options);
  run.solves += solvesOf(run.design);
  if (!run.design.solved()) return run;
  certifyOrCentre(run, spec, poly, solver, options);
  return run;
}

DesignRun designForRate(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                                  const solver::SdpOptions& options) {
  DesignRun run;
  run.strictnessUsed = spec.design.strictness;
  synth::Synthesis& d = run.design;
  d.poly = poly;
  d.cost = synth::makeCostWeight(spec.design);
  d.scaling.d = Eigen::VectorXd::Ones(poly.A.rows());
  const synth::DesignData data = synth::makeDesignData(spec, poly, d.cost);
  const sampled::DiscreteDesign dd = sampled::designDiscrete(data, spec.firmware.rateHz, solver, options);
  d.step1.solve = dd.step1;
  d.step2.solve = dd.step2;
  if (!dd.solved()) return run;
  d.K = dd.K;
  d.L = dd.L;
  d.Pc = dd.Pc;
  d.P0 = dd.P0;
  const verify::CostTerms cost{d.cost.M, d.cost.Mplus, spec.design.decayRate};
  const synth::ObserverSolution found = synth::findLyapunov(data, d.K, d.L, solver, options);
  if (found.outcome.ok()) {
    d.Pc = found.Pc;
    d.P0 = found.P0;
    d.costBound = data.x0.dot(d.Pc * data.x0) + data.e0.dot(d.P0 * data.e0);
    run.augmented = verify::certifyAugmented(poly, cost, d.K, d.L, d.Pc, d.P0, spec.design.verifyMargin);
  } else {
    run.augmented = verify::Certificate{};
    run.augmented.claim = "dV/dt + [x;u]^T M+ [x;u] + 2 mu V < 0 at every vertex (a_c, a_o, b) of the augmented system";
    run.augmented.failures.push_back("no continuous Lyapunov matrix found for these gains (" + found.outcome.solve.message + ")");
  }
  return run;
}

}  // namespace obsctl::pipeline
