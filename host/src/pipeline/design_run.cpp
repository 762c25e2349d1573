#include "pipeline/design_run.hpp"

#include <algorithm>
#include <sstream>

#include "relax/relaxed_design.hpp"

namespace obsctl::pipeline {
namespace {

// The margin, in the original coordinates, that meets the relative target with room to
// spare: the target times the largest vertex block. 0 when the certificate already holds.
double marginFor(const verify::Certificate& cert, double verifyMargin) {
  if (cert.certified) return 0.0;
  double size = 0.0;
  for (const auto& v : cert.vertices) size = std::max(size, v.size);
  return 10.0 * verifyMargin * size;
}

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

// Certifies; when a certificate falls short, re-centres its Lyapunov matrices for the same
// gains (synth::centreLyapunov) with a few size bounds, and keeps, for each of the two
// certificates, whichever candidate the exact check proves with the larger margin.
void certifyOrCentre(DesignRun& run, const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                     const solver::SdpOptions& options) {
  certify(run, spec, poly);
  const double before[2] = {run.controller.minRelativeMargin, run.augmented.minRelativeMargin};
  // Each re-centring may raise V(0) to twice the solve's own, never twice an earlier
  // re-centring's (synth::centreLyapunov caps it relative to costBound).
  const double solvedCost = run.design.costBound;
  for (const double factor : {1.0, 10.0, 100.0}) {
    if (run.augmented.certified && run.controller.certified) break;
    DesignRun candidate = run;
    candidate.design.costBound = solvedCost;
    std::string note;
    const bool changed = synth::centreLyapunov(candidate.design, spec, !run.controller.certified, !run.augmented.certified,
                                               factor, solver, options, note);
    run.solves += (run.controller.certified ? 0 : 1) + (run.augmented.certified ? 0 : 1);
    if (!changed) continue;
    certify(candidate, spec, poly);
    if (candidate.controller.minRelativeMargin > run.controller.minRelativeMargin) {
      run.design.PcStateFeedback = candidate.design.PcStateFeedback;
      run.controller = candidate.controller;
    }
    if (candidate.augmented.minRelativeMargin > run.augmented.minRelativeMargin) {
      run.design.Pc = candidate.design.Pc;
      run.design.P0 = candidate.design.P0;
      run.design.costBound = candidate.design.costBound;
      run.augmented = candidate.augmented;
    }
  }
  if (before[0] != run.controller.minRelativeMargin || before[1] != run.augmented.minRelativeMargin) {
    std::ostringstream line;
    line << "relative margins " << before[0] << " (state feedback) and " << before[1]
         << " (augmented) below verify_margin " << spec.design.verifyMargin
         << ": Lyapunov matrices re-centred for the same gains, now " << run.controller.minRelativeMargin << " and "
         << run.augmented.minRelativeMargin;
    run.notes.push_back(line.str());
  }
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
  for (int attempt = 0; attempt < 3; ++attempt) {
    if (run.augmented.certified && run.controller.certified) return run;
    // Margins only grow: a step that certified keeps the margin it certified with.
    synth::Margins margins = run.design.margins;
    margins.controller = std::max(margins.controller, marginFor(run.controller, spec.design.verifyMargin));
    margins.augmented = std::max(margins.augmented, marginFor(run.augmented, spec.design.verifyMargin));
    if (margins.controller == run.design.margins.controller && margins.augmented == run.design.margins.augmented)
      return run;
    DesignRun next = run;
    next.design = synth::synthesize(spec, poly, solver, options, margins);
    next.solves += solvesOf(next.design);
    std::ostringstream note;
    note << "relative margins " << run.controller.minRelativeMargin << " (state feedback) and "
         << run.augmented.minRelativeMargin << " (augmented) against verify_margin " << spec.design.verifyMargin
         << ": solved again with margins " << margins.controller << " and " << margins.augmented
         << " in the original coordinates";
    if (!next.design.solved()) {
      note << ", which failed (" << next.design.step1.solve.message << " / " << next.design.step2.solve.message
           << "); the previous design is kept";
      run.solves = next.solves;
      run.notes.push_back(note.str());
      return run;
    }
    next.notes.push_back(note.str());
    certifyOrCentre(next, spec, poly, solver, options);
    run = std::move(next);
  }
  return run;
}

}  // namespace obsctl::pipeline
