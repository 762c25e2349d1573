// Table I's thin cells against a margin imposed on step 1: for a spec (default
// specs/table1.toml) at one gamma, step 1 is solved with its state-feedback block held
// below -m I in the original coordinates (synth::Margins, a different K for each m), then
// step 2 for that K; each row gives the proven relative margins of both certificates and
// the ceilings no P can pass for those gains (synth::marginCeiling), and what the
// pipeline's margin-maximising second solve of each step proves for that K. It answers
// whether another K lifts a C* cell to C at the spec's verify_margin.
//
//   thin_cells GAMMA [SPEC] [M...] [--size F]
//   (M: absolute step-1 margins, default a decade ladder; F: the second solves' size factor, 1)
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "polytope/polytope.hpp"
#include "spec/spec.hpp"
#include "spec/spec_edits.hpp"
#include "synth/synthesis.hpp"
#include "verify/certificate.hpp"

int main(int argc, char** argv) {
  using namespace obsctl;
  if (argc < 2) {
    std::cerr << "usage: thin_cells GAMMA [SPEC] [M...]\n";
    return 2;
  }
  const std::string gamma = argv[1];
  const std::string path = argc > 2 ? argv[2] : OBSCTL_SOURCE_DIR "/specs/table1.toml";
  std::vector<double> margins;
  double sizeFactor = 1.0;
  for (int i = 3; i < argc; ++i) {
    if (std::string(argv[i]) == "--size" && i + 1 < argc)
      sizeFactor = std::atof(argv[++i]);
    else
      margins.push_back(std::atof(argv[i]));
  }
  if (margins.empty()) margins = {0.0, 1e-6, 1e-4, 1e-2, 1.0, 1e2};
  const Spec spec = parseSpec(editedSpecText(readSpecText(path), path, {parseSpecEdit("parameters.gamma=" + gamma)}), path);
  const Polytope poly = buildPolytope(spec);
  const auto solver = solver::makeCsdpSolver();
  const double vm = spec.design.verifyMargin;
  std::cout << "gamma " << gamma << ", verify_margin " << vm << ", second solves' size factor " << sizeFactor << "\n"
            << "| step-1 margin m | ||K|| | step 1 relative | step 1 ceiling | step 2 relative | step 2 ceiling | V(0) | step 1 re-centred | step 2 re-centred (L new) | its V(0) |\n"
            << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const double m : margins) {
    synth::Margins want;
    want.controller = m;
    const synth::Synthesis d = synth::synthesize(spec, poly, *solver, {}, want);
    std::cout << "| " << m << " | ";
    if (!d.step1.ok()) {
      std::cout << "step 1 failed: " << d.step1.solve.message << " | | | | | |\n";
      continue;
    }
    const verify::CostTerms cost{d.cost.M, d.cost.Mplus, spec.design.decayRate};
    const verify::Certificate c = verify::certifyController(poly, cost, d.K, d.PcStateFeedback, vm);
    std::cout << d.K.operatorNorm() << " | " << c.minRelativeMargin << " | " << synth::marginCeiling(d, spec, true, *solver, {})
              << " | ";
    if (!d.step2.ok()) {
      std::cout << "step 2 failed | | |\n";
      continue;
    }
    const verify::Certificate a = verify::certifyAugmented(poly, cost, d.K, d.L, d.Pc, d.P0, vm);
    std::cout << a.minRelativeMargin << " | " << synth::marginCeiling(d, spec, false, *solver, {}) << " | " << d.costBound << " | ";
    // The pipeline's own second solve for each step (margin maximised, V(0) within twice
    // the first), proven exactly.
    synth::Synthesis c1 = d, c2 = d;
    std::string note;
    synth::centreLyapunov(c1, spec, true, false, sizeFactor, *solver, {}, note);
    std::cout << verify::certifyController(poly, cost, c1.K, c1.PcStateFeedback, vm).minRelativeMargin << " | ";
    synth::centreLyapunov(c2, spec, false, true, sizeFactor, *solver, {}, note, true);
    std::cout << verify::certifyAugmented(poly, cost, c2.K, c2.L, c2.Pc, c2.P0, vm).minRelativeMargin << " | " << c2.costBound << " |\n";
  }
  return 0;
}
