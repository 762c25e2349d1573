#include "audit/gains_audit.hpp"

#include "pipeline/gain_bounds.hpp"
#include "relax/relaxed_certificate.hpp"
#include "relax/relaxed_design.hpp"
#include "relax/relaxed_lmis.hpp"
#include "sampled_check/sampled_check.hpp"

namespace obsctl::audit {

bool PartAudit::unstable() const {
  for (const auto& m : modes)
    if (m.spectralAbscissa >= 0.0) return true;
  return false;
}

GainsAudit auditGains(const Spec& spec, const Polytope& poly, const io::Gains& gains, const solver::SdpSolver& solver,
                      const solver::SdpOptions& options) {
  GainsAudit a;
  a.weight = synth::makeCostWeight(spec.design);
  const synth::DesignData data = synth::makeDesignData(spec, poly, a.weight);
  const verify::CostTerms cost{a.weight.M, a.weight.Mplus, spec.design.decayRate};
  const double required = spec.design.verifyMargin;

  const bool relaxed = gains.relaxation == "d-scaling" ||
                       (gains.relaxation.empty() && relax::chooseRelaxation(spec, poly).relaxation == "d-scaling");
  a.partsSkipped = relaxed && gains.Pc && gains.P0;
  if (!a.partsSkipped) {
    a.controller.modes = verify::controllerModes(poly, gains.K);
    a.observer.modes = verify::observerModes(poly, gains.L);
    if (!a.controller.unstable()) {
      const synth::LyapunovSearch found = synth::findControllerLyapunov(data, gains.K, solver, options);
      if (found.outcome.ok())
        a.controller.cert = verify::certifyController(poly, cost, gains.K, found.P, required);
      else
        a.controller.notFound = found.outcome.solve.message;
    }
    if (!a.observer.unstable()) {
      const synth::LyapunovSearch found = synth::findObserverLyapunov(data, gains.L, solver, options);
      if (found.outcome.ok())
        a.observer.cert = verify::certifyObserver(poly, spec.design.decayRate, gains.L, found.P, required);
      else
        a.observer.notFound = found.outcome.solve.message;
    }
  }

  // A design on the D-scaled relaxation (the file says so, or the spec would choose it) is
  // proven the way it was made: its own LMI and the lemma, polynomial in q, never its
  // 4^q 2^r vertex blocks. The file's multiplier is used when it has one, else one is
  // searched for (a small LMI); either way only the exact proof decides.
  ClosedLoopAudit& c = a.closedLoop;
  if (gains.Pc && gains.P0 && relaxed) {
    Eigen::VectorXd multiplier;
    if (gains.multiplier) {
      c.route = ClosedLoopRoute::RelaxedFileMultiplier;
      multiplier = *gains.multiplier;
    } else {
      c.route = ClosedLoopRoute::RelaxedSearchedMultiplier;
      multiplier = relax::findAugmentedMultiplier(data, gains.K, gains.L, *gains.Pc, *gains.P0, solver, options);
    }
    if (multiplier.size() == 0)
      c.notFound = "no multiplier found for the relaxation";
    else
      c.cert = relax::certifyAugmentedRelaxed(poly, cost, gains.K, gains.L, *gains.Pc, *gains.P0, multiplier, required);
  } else if (gains.Pc && gains.P0) {
    c.route = ClosedLoopRoute::FileLyapunov;
    c.cert = verify::certifyAugmented(poly, cost, gains.K, gains.L, *gains.Pc, *gains.P0, required);
  } else if (a.controller.certified() && a.observer.certified()) {
    c.route = ClosedLoopRoute::Searched;
    const synth::ObserverSolution found = synth::findLyapunov(data, gains.K, gains.L, solver, options);
    if (found.outcome.ok())
      c.cert = verify::certifyAugmented(poly, cost, gains.K, gains.L, found.Pc, found.P0, required);
    else
      c.notFound = found.outcome.solve.message;
  }
  // The refused end of the rate range is proven (CSDP's infeasibility certificate checked
  // exactly).
  a.sampled = sampled::checkSampled(spec, poly, gains.K, gains.L, a.weight.Mplus, solver, options, true);
  // Gains over the spec's bounds do not meet the spec, however stable the loop they make.
  a.overBound = pipeline::gainBoundViolations(spec, gains.K, gains.L);
  return a;
}

}  // namespace obsctl::audit
