#include "synth_run/synth_text.hpp"

#include "pipeline/design_text.hpp"

namespace obsctl::synth_run {

void printSpecAndPolytope(std::ostream& out, const Spec& spec, const Polytope& poly) {
  out << "spec " << spec.path << " (" << spec.name << ", n=" << spec.n() << " m=" << spec.m() << " p=" << spec.p()
      << ", sha256 " << spec.sha256.substr(0, 16) << "...)\n";
  pipeline::printPolytope(out, poly);
}

void printDesign(std::ostream& out, const Spec& spec, const pipeline::DesignRun& run, bool forRate) {
  const synth::Synthesis& design = run.design;
  pipeline::printCostWeight(out, design.cost);
  if (forRate) out << "design.loop = \"sampled\": steps 1 and 2 for the Euler loop at " << spec.firmware.rateHz << " Hz\n";
  if (!design.scalingReason.empty()) out << "scaling: " << (design.scaled ? "applied" : "tried") << " (" << design.scalingReason << ")\n";
  out << "relaxation: " << run.relaxation << " (" << run.relaxationReason << "), " << run.solves << " LMI solves\n";
  for (const auto& note : run.notes) out << "retry: " << note << "\n";
  pipeline::printStep(out, "step 1 (controller K)", design.step1);
  if (design.step1.ok()) pipeline::printStep(out, "step 2 (observer L)", design.step2);
}

std::string noGainsReason(const Spec& spec, const synth::Synthesis& design) {
  const synth::StepOutcome& failed = design.step1.ok() ? design.step2 : design.step1;
  return spec.path + ": " + (design.step1.ok() ? "step 2 (observer)" : "step 1 (controller)") +
         " found no gains: " + failed.solve.message;
}

void printGains(std::ostream& out, const Spec& spec, const Polytope& poly, const pipeline::DesignRun& run, bool forRate,
                bool verbose) {
  const synth::Synthesis& design = run.design;
  out << "K = " << pipeline::formatMatrix(design.K) << "  (||K|| = " << design.K.operatorNorm() << ", bound " << spec.design.maxGainK << ")\n";
  out << "L = " << pipeline::formatMatrix(design.L) << "  (||L|| = " << design.L.operatorNorm() << ", bound " << spec.design.maxGainL << ")\n";
  if (!forRate)
    out << "cost bound J <= x0^T Pc x0 + e0^T P0 e0 = " << design.costBound << (poly.regional ? " (regional)" : "") << "\n";
  out << "continuous certificate:\n";
  pipeline::printCertificate(out, run.augmented, verbose);
}

}  // namespace obsctl::synth_run
