#include "pipeline/design_run.hpp"

#include <algorithm>
#include <sstream>

namespace obsctl::pipeline {
namespace {

// True when every failure is a vertex whose block was proven negative definite, only with
// too small a relative margin.
bool onlyMarginShort(const verify::Certificate& cert) {
  if (cert.certified || cert.vertices.empty()) return false;
  for (const auto& v : cert.vertices)
    if (!v.ok && v.margin <= 0.0) return false;
  return cert.failures.size() == static_cast<std::size_t>(std::count_if(
                                      cert.vertices.begin(), cert.vertices.end(), [](const auto& v) { return !v.ok; }));
}

}  // namespace

DesignRun designAndCertify(const Spec& spec, const Polytope& poly, const solver::SdpSolver& solver,
                           const solver::SdpOptions& options) {
  Spec current = spec;
  DesignRun run;
  for (int attempt = 0;; ++attempt) {
    run.strictnessUsed = current.design.strictness;
    run.design = synth::synthesize(current, poly, solver, options);
    if (!run.design.solved()) return run;
    const verify::CostTerms cost{run.design.cost.M, run.design.cost.Mplus, spec.design.decayRate};
    run.augmented = verify::certifyAugmented(poly, cost, run.design.K, run.design.L, run.design.Pc, run.design.P0,
                                             spec.design.verifyMargin);
    run.controller = verify::certifyController(poly, cost, run.design.K, run.design.PcStateFeedback,
                                               spec.design.verifyMargin);
    if (run.augmented.certified || attempt == 3 || !onlyMarginShort(run.augmented)) return run;
    const double achieved = std::max(run.augmented.minRelativeMargin, 1e-30);
    const double factor = std::min(1e4, 10.0 * spec.design.verifyMargin / achieved);
    std::ostringstream note;
    note << "relative margin " << achieved << " below verify_margin " << spec.design.verifyMargin
         << ": strictness raised from " << current.design.strictness << " to " << current.design.strictness * factor;
    run.notes.push_back(note.str());
    current.design.strictness *= factor;
  }
}

}  // namespace obsctl::pipeline
