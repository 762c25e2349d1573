#include "relax/relaxed_design.hpp"

#include <algorithm>
#include <sstream>

#include "relax/lft.hpp"
#include "relax/relaxed_certificate.hpp"
#include "relax/relaxed_lmis.hpp"
#include "synth/cost_weight.hpp"

namespace obsctl::relax {
namespace {

using Eigen::MatrixXd;

constexpr double kScaleSpread = 1e2;  // the vertex synthesis scales above 1e3

std::string count(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// What one pass of both steps left in solver coordinates, for a second pass of step 2 alone.
struct Pass {
  synth::Scaling scaling;
  bool scaled = false;
  MatrixXd Ks;  // step 1's K in solver coordinates
  MatrixXd PcS;  // step 1's Pc = W^-1 in solver coordinates
};

// Step 2's decision variables (Pc, P0, Z) above which Pc is restricted to alpha times step
// 1's Pc (solveObserverRelaxed's pcShape). CSDP's Cholesky of its dense Schur complement
// grows as their cube: on this machine the full step 2 of the chain of 16 (6,200
// variables) took 110 s of CPU, the restricted one (4,100) BENCH_FIGURE; the chain of 8
// (1,600) is below and keeps its full Pc.
constexpr double kFullPcVariables = 3000;

bool restrictPc(const synth::DesignData& data) {
  const double n = static_cast<double>(data.poly.A.rows()), p = static_cast<double>(data.poly.C.rows());
  return n * (n + 1) + n * p > kFullPcVariables;
}

void step1(pipeline::DesignRun& run, const synth::DesignData& data, Pass& pass, const solver::SdpSolver& solver,
           const solver::SdpOptions& options) {
  synth::Synthesis& d = run.design;
  const RelaxedController c = solveControllerRelaxed(data, solver, options);
  ++run.solves;
  d.step1 = c.outcome;
  d.step1.scaled = pass.scaled;
  d.step2 = synth::StepOutcome{};
  if (!c.outcome.ok()) return;
  pass.Ks = c.K;
  pass.PcS = 0.5 * (c.W.inverse() + c.W.inverse().transpose());
  d.K = pass.scaled ? pass.scaling.gainKBack(c.K) : c.K;
  const MatrixXd wInv = c.W.inverse();
  const MatrixXd sym = 0.5 * (wInv + wInv.transpose());
  d.PcStateFeedback = pass.scaled ? pass.scaling.lyapunovBack(sym) : sym;
  run.multiplierController = pass.scaled ? controllerMultiplierBack(pass.scaling, d.poly, c.multiplier) : c.multiplier;
}

void step2(pipeline::DesignRun& run, const synth::DesignData& data, const synth::DesignData& original, const Pass& pass,
           const solver::SdpSolver& solver, const solver::SdpOptions& options) {
  synth::Synthesis& d = run.design;
  const RelaxedObserver o = solveObserverRelaxed(data, pass.Ks, solver, options, restrictPc(data) ? &pass.PcS : nullptr);
  ++run.solves;
  d.step2 = o.outcome;
  d.step2.scaled = pass.scaled;
  if (!o.outcome.ok()) return;
  d.L = pass.scaled ? pass.scaling.gainLBack(o.L) : o.L;
  d.Pc = pass.scaled ? pass.scaling.lyapunovBack(o.Pc) : o.Pc;
  d.P0 = pass.scaled ? pass.scaling.lyapunovBack(o.P0) : o.P0;
  d.costBound = original.x0.dot(d.Pc * original.x0) + original.e0.dot(d.P0 * original.e0);
  run.multiplierAugmented = pass.scaled ? augmentedMultiplierBack(pass.scaling, d.poly, o.multiplier) : o.multiplier;
}

void certifyController(pipeline::DesignRun& run, const Spec& spec) {
  const synth::Synthesis& d = run.design;
  const verify::CostTerms cost{d.cost.M, d.cost.Mplus, spec.design.decayRate};
  run.controller = certifyControllerRelaxed(d.poly, cost, d.K, d.PcStateFeedback, run.multiplierController, spec.design.verifyMargin);
}

void certifyAugmented(pipeline::DesignRun& run, const Spec& spec) {
  const synth::Synthesis& d = run.design;
  const verify::CostTerms cost{d.cost.M, d.cost.Mplus, spec.design.decayRate};
  run.augmented = certifyAugmentedRelaxed(d.poly, cost, d.K, d.L, d.Pc, d.P0, run.multiplierAugmented, spec.design.verifyMargin);
}

void certify(pipeline::DesignRun& run, const Spec& spec) {
  certifyController(run, spec);
  certifyAugmented(run, spec);
}

// The margin, in the original coordinates, that meets the relative target with room to
// spare: ten times the target times the certificate's size bound.
double marginFor(const verify::Certificate& cert, double verifyMargin) {
  double size = 0.0;
  for (const auto& v : cert.vertices) size = std::max(size, v.size);
  return 10.0 * verifyMargin * size;
}

}  // namespace

Choice chooseRelaxation(const Spec& spec, const Polytope& poly) {
  const std::string& mode = spec.design.relaxation;
  const double blocks = augmentedVertexCount(poly);
  if (mode == "vertices") return {"vertices", "requested"};
  if (mode == "d-scaling") return {"d-scaling", "requested"};
  if (blocks > kAutoVertexLimit)
    return {"d-scaling", "auto: " + count(blocks) + " step-2 vertex blocks, above " + count(kAutoVertexLimit)};
  return {"vertices", "auto: " + count(blocks) + " step-2 vertex blocks, at most " + count(kAutoVertexLimit)};
}

pipeline::DesignRun designRelaxed(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                                  const solver::SdpOptions& options) {
  pipeline::DesignRun run;
  run.relaxation = "d-scaling";
  run.strictnessUsed = spec.design.strictness;
  synth::Synthesis& d = run.design;
  d.poly = poly;
  d.cost = synth::makeCostWeight(spec.design);
  const synth::DesignData original = synth::makeDesignData(spec, poly, d.cost);
  d.scaling.d = Eigen::VectorXd::Ones(poly.A.rows());

  const std::string& mode = spec.design.scaling;
  const double spread = synth::Scaling::spread(poly);
  // The relaxation's blocks carry the radii squared (V^T D V) beside the Lyapunov matrices'
  // columns (U), so they are worse conditioned than a vertex block: Table I at gamma = 333
  // (a spread of 333) solves unscaled and fails the exact check, and certifies scaled.
  bool scale = mode == "on" || (mode == "auto" && spread > kScaleSpread);
  if (scale) d.scalingReason = mode == "on" ? "requested" : "entries of A span a ratio of " + std::to_string(spread);

  Pass pass;
  for (int attempt = 0; attempt < 2; ++attempt) {
    pass.scaled = scale;
    pass.scaling = scale ? synth::Scaling::balance(poly) : d.scaling;
    const synth::DesignData data = scale ? pass.scaling.apply(original) : original;
    step1(run, data, pass, solver, options);
    if (d.step1.ok()) step2(run, data, original, pass, solver, options);
    if (d.solved() || scale || mode != "auto") break;
    scale = true;
    d.scalingReason = "the unscaled solve failed";
  }
  if (!d.solved()) {
    if (d.step1.ok()) certifyController(run, spec);  // step 1 on its own, for reports
    return run;
  }
  d.scaled = pass.scaled;
  d.scaling = pass.scaling;
  certify(run, spec);
  if (run.controller.certified && run.augmented.certified) return run;

  // One more solve of each step that fell short, with the margin it lacked imposed in the
  // original coordinates; a new K needs a new step 2.
  const double vm = spec.design.verifyMargin;
  synth::Margins margins;
  margins.controller = run.controller.certified ? 0.0 : marginFor(run.controller, vm);
  margins.augmented = run.augmented.certified && run.controller.certified ? 0.0 : marginFor(run.augmented, vm);
  pipeline::DesignRun next = run;
  next.design.margins = margins;
  synth::DesignData data = pass.scaled ? pass.scaling.apply(original) : original;
  Pass again = pass;
  if (!run.controller.certified) {
    data.margin = margins.controller;
    step1(next, data, again, solver, options);
  }
  data.margin = margins.augmented;
  if (next.design.step1.ok()) step2(next, data, original, again, solver, options);
  std::ostringstream note;
  note << "relative margins " << run.controller.minRelativeMargin << " (state feedback) and " << run.augmented.minRelativeMargin
       << " (augmented) against verify_margin " << vm << ": " << (run.controller.certified ? "step 2" : "both steps")
       << " solved again with margins " << margins.controller << " and " << margins.augmented
       << " in the original coordinates, cost still minimised";
  if (!next.design.solved()) {
    note << ", which failed (" << next.design.step1.solve.message << " / " << next.design.step2.solve.message
         << "); the first design is kept";
    run.solves = next.solves;
    run.notes.push_back(note.str());
    return run;
  }
  certify(next, spec);
  next.notes.push_back(note.str());
  return next;
}

}  // namespace obsctl::relax
