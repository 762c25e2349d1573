#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "pipeline/gain_bounds.hpp"
#include "pipeline/design_text.hpp"
#include "sampled_check/sampled_text.hpp"
#include "io/gains_file.hpp"
#include "relax/relaxed_certificate.hpp"
#include "relax/relaxed_design.hpp"
#include "relax/relaxed_lmis.hpp"
#include "verify/certificate.hpp"

namespace obsctl::cli {
namespace {

bool anyUnstable(const std::vector<verify::VertexModes>& modes) {
  for (const auto& m : modes)
    if (m.spectralAbscissa >= 0.0) return true;
  return false;
}

}  // namespace

// Audits gains from any source. With Pc and P0 in the file the augmented certificate is
// checked directly; otherwise each part is searched for and then proven exactly. An
// unstable vertex is reported as the reason no certificate can exist.
int runVerify(const std::string& specPath, const std::string& gainsPath, const CommonOptions& common,
              VerifySummary* summary) {
  const Spec spec = loadSpec(specPath);
  const Polytope poly = buildPolytope(spec);
  const io::Gains gains = io::readGains(gainsPath, spec.n(), spec.m(), spec.p());
  const auto solver = solver::makeCsdpSolver();
  solver::SdpOptions options;
  options.verbose = common.verbose;
  const synth::CostWeight weight = synth::makeCostWeight(spec.design);
  const synth::DesignData data = synth::makeDesignData(spec, poly, weight);
  const verify::CostTerms cost{weight.M, weight.Mplus, spec.design.decayRate};
  const double required = spec.design.verifyMargin;

  std::cout << "verify " << gainsPath << " against " << spec.path << (gains.source.empty() ? "" : "\n  source: " + gains.source) << "\n";
  std::cout << "K = " << pipeline::formatMatrix(gains.K) << "\nL = " << pipeline::formatMatrix(gains.L) << "\n";
  pipeline::printPolytope(std::cout, poly);
  pipeline::printCostWeight(std::cout, weight);

  // A design on the D-scaled relaxation with its Pc and P0 is proven the way it was made
  // (below); the separate controller and observer checks would search and prove at every
  // vertex, 2^q and 2^q 2^r of them, which is what the relaxation exists to avoid.
  const bool relaxed = gains.relaxation == "d-scaling" || (gains.relaxation.empty() && relax::chooseRelaxation(spec, poly).relaxation == "d-scaling");
  const bool partsSkipped = relaxed && gains.Pc && gains.P0;
  const std::vector<verify::VertexModes> cModes = partsSkipped ? std::vector<verify::VertexModes>{} : verify::controllerModes(poly, gains.K);
  const std::vector<verify::VertexModes> oModes = partsSkipped ? std::vector<verify::VertexModes>{} : verify::observerModes(poly, gains.L);
  if (partsSkipped)
    std::cout << "controller and observer: not checked separately (D-scaled relaxation: " << std::ldexp(1.0, static_cast<int>(poly.fCoords.size()))
              << " and " << std::ldexp(1.0, static_cast<int>(poly.fCoords.size() + poly.gCoords.size()))
              << " vertices); the closed-loop certificate below is the claim\n";
  bool controllerOk = false;
  bool observerOk = false;
  if (!partsSkipped) {
    std::cout << "controller (state feedback u = -K x):\n";
    pipeline::printModes(std::cout, "A(a_c) - B K", cModes);
    if (anyUnstable(cModes)) {
      std::cout << "NOT CERTIFIED: an unstable vertex admits no quadratic certificate\n";
    } else {
      const synth::LyapunovSearch found = synth::findControllerLyapunov(data, gains.K, *solver, options);
      if (!found.outcome.ok()) {
        std::cout << "NOT CERTIFIED: no common Lyapunov matrix found (" << found.outcome.solve.message << ")\n";
      } else {
        const verify::Certificate cert = verify::certifyController(poly, cost, gains.K, found.P, required);
        pipeline::printCertificate(std::cout, cert, true);
        controllerOk = cert.certified;
      }
    }

    std::cout << "observer (error dynamics e' = (A(a_o) - L G(b)) e):\n";
    pipeline::printModes(std::cout, "A(a_o) - L G(b)", oModes);
    if (anyUnstable(oModes)) {
      for (const auto& m : oModes)
        if (m.spectralAbscissa >= 0.0)
          std::cout << "NOT CERTIFIED: at vertex " << m.label << " A - L G has an eigenvalue with real part "
                    << m.spectralAbscissa << ", so no common quadratic certificate exists\n";
    } else {
      const synth::LyapunovSearch found = synth::findObserverLyapunov(data, gains.L, *solver, options);
      if (!found.outcome.ok()) {
        std::cout << "NOT CERTIFIED: no common Lyapunov matrix found (" << found.outcome.solve.message << ")\n";
      } else {
        const verify::Certificate cert = verify::certifyObserver(poly, spec.design.decayRate, gains.L, found.P, required);
        pipeline::printCertificate(std::cout, cert, true);
        observerOk = cert.certified;
      }
    }
  }

  bool augmentedOk = false;
  // A design on the D-scaled relaxation (the file says so, or the spec would choose it) is
  // proven the way it was made: its own LMI and the lemma, polynomial in q, never its
  // 4^q 2^r vertex blocks. The file's multiplier is used when it has one, else one is
  // searched for (a small LMI); either way only the exact proof decides.
  if (gains.Pc && gains.P0 && relaxed) {
    Eigen::VectorXd multiplier;
    if (gains.multiplier) {
      std::cout << "augmented closed loop, with the file's Pc, P0 and D-scaled relaxation multiplier:\n";
      multiplier = *gains.multiplier;
    } else {
      std::cout << "augmented closed loop, with the file's Pc and P0 and a D-scaled relaxation multiplier searched:\n";
      multiplier = relax::findAugmentedMultiplier(data, gains.K, gains.L, *gains.Pc, *gains.P0, *solver, options);
    }
    if (multiplier.size() == 0) {
      std::cout << "NOT CERTIFIED: no multiplier found for the relaxation\n";
    } else {
      const verify::Certificate cert =
          relax::certifyAugmentedRelaxed(poly, cost, gains.K, gains.L, *gains.Pc, *gains.P0, multiplier, required);
      pipeline::printCertificate(std::cout, cert, common.verbose);
      augmentedOk = cert.certified;
    }
  } else if (gains.Pc && gains.P0) {
    std::cout << "augmented closed loop, with the file's Pc and P0:\n";
    const verify::Certificate cert = verify::certifyAugmented(poly, cost, gains.K, gains.L, *gains.Pc, *gains.P0, required);
    pipeline::printCertificate(std::cout, cert, common.verbose);
    augmentedOk = cert.certified;
  } else if (controllerOk && observerOk) {
    std::cout << "augmented closed loop (guaranteed cost), Lyapunov matrices searched:\n";
    const synth::ObserverSolution found = synth::findLyapunov(data, gains.K, gains.L, *solver, options);
    if (!found.outcome.ok()) {
      std::cout << "NOT CERTIFIED: no certificate found (" << found.outcome.solve.message << ")\n";
    } else {
      const verify::Certificate cert = verify::certifyAugmented(poly, cost, gains.K, gains.L, found.Pc, found.P0, required);
      pipeline::printCertificate(std::cout, cert, common.verbose);
      augmentedOk = cert.certified;
    }
  } else {
    std::cout << "augmented closed loop: not attempted, a part above is not certified\n";
  }
  // The loop the firmware would run with these gains, at the spec's rate; the refused end
  // of the range is proven (CSDP's infeasibility certificate checked exactly).
  const sampled::SampledVerdict sampledVerdict = sampled::checkSampled(spec, poly, gains.K, gains.L, weight.Mplus, *solver, options, true);
  sampled::printSampled(std::cout, sampledVerdict, common.verbose);
  // Gains over the spec's bounds do not meet the spec, however stable the loop they make.
  const std::vector<std::string> overBound = pipeline::gainBoundViolations(spec, gains.K, gains.L);
  for (const std::string& line : overBound) std::cout << "NOT WITHIN THE SPEC'S BOUNDS: " << line << "\n";
  for (const std::string& caveat : poly.warnings) std::cout << "CAVEAT: " << caveat << "\n";
  std::cout << "verdict: "
            << (partsSkipped ? std::string("controller and observer not checked separately")
                             : std::string("controller ") + (controllerOk ? "certified" : "NOT certified") + ", observer " +
                                   (observerOk ? "certified" : "NOT certified"))
            << ", closed loop " << (augmentedOk ? "certified" : "NOT certified")
            << (overBound.empty() ? "" : ", gains over the spec's bounds")
            << (poly.warnings.empty() ? ""
                                      : ", assuming " + std::to_string(poly.warnings.size()) +
                                            " user Jacobian bound(s) not proven (CAVEAT above)")
            << " (continuous); " << sampled::sampledSummary(sampledVerdict) << "\n";
  if (summary != nullptr) {
    *summary = VerifySummary{controllerOk, observerOk, augmentedOk, "", 0.0, {}};
    summary->sampled = sampledVerdict;
    for (const auto& m : oModes)
      if (m.spectralAbscissa >= 0.0 && m.spectralAbscissa > summary->worstObserverAbscissa) {
        summary->worstObserverVertex = m.label;
        summary->worstObserverAbscissa = m.spectralAbscissa;
      }
  }
  return augmentedOk && overBound.empty() ? exit_code::ok : exit_code::notCertified;
}

}  // namespace obsctl::cli
