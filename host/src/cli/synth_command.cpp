#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "bounds/loop_vertices.hpp"
#include "bounds/noise_design.hpp"
#include "bounds/bounds_text.hpp"
#include "pipeline/design_text.hpp"
#include "sampled_check/sampled_text.hpp"
#include "codegen/firmware_build.hpp"
#include "codegen/fixed_point_writer.hpp"
#include "pipeline/gain_bounds.hpp"
#include "io/gains_file.hpp"
#include "util/atomic_file.hpp"
#include "util/phase_clock.hpp"
#include "pipeline/design_run.hpp"
#include "spec/input_error.hpp"
#include "spec/spec_edits.hpp"
#include "reference/c_compiler.hpp"
#include "reference/discrete_reference.hpp"

namespace obsctl::cli {

int runSynth(const std::string& specPath, const std::string& outDir, const CommonOptions& common,
             SynthSummary* summary, const std::vector<std::string>& sets) {
  util::PhaseClock clock;
  std::vector<SpecEdit> edits;
  for (const std::string& s : sets) edits.push_back(parseSpecEdit(s));
  const std::string editedText = edits.empty() ? "" : editedSpecText(readSpecText(specPath), specPath, edits);
  // An error in the edited spec is placed in the edited text (spec.toml), not the file.
  const Spec spec = edits.empty() ? loadSpec(specPath) : parseSpec(editedText, specPath + " with --set");
  const Polytope poly = buildPolytope(spec);
  const auto csdp = solver::makeCsdpSolver();
  const solver::CountingSolver counted(*csdp);
  const solver::SdpSolver& sdp = counted;
  const auto lap = [&](const char* phase) { clock.lap(phase, counted.solves()); };
  lap("spec and polytope");
  solver::SdpOptions options;
  options.verbose = common.verbose;

  std::cout << "spec " << spec.path << " (" << spec.name << ", n=" << spec.n() << " m=" << spec.m() << " p=" << spec.p()
            << ", sha256 " << spec.sha256.substr(0, 16) << "...)\n";
  pipeline::printPolytope(std::cout, poly);
  const bool forRate = spec.design.loop == "sampled";
  if (forRate && spec.firmware.integrator != "euler")
    throw InputError(spec.path, "design.loop", "\"sampled\" designs for the Euler loop; firmware.integrator is \"" +
                                                   spec.firmware.integrator + "\"");
  pipeline::DesignRun run = forRate ? pipeline::designForRate(spec, poly, sdp, options) : pipeline::designAndCertify(spec, poly, sdp, options);
  lap("design (steps 1 and 2, exact check)");
  const synth::Synthesis& design = run.design;
  pipeline::printCostWeight(std::cout, design.cost);
  if (forRate) std::cout << "design.loop = \"sampled\": steps 1 and 2 for the Euler loop at " << spec.firmware.rateHz << " Hz\n";
  if (!design.scalingReason.empty()) std::cout << "scaling: " << (design.scaled ? "applied" : "tried") << " (" << design.scalingReason << ")\n";
  std::cout << "relaxation: " << run.relaxation << " (" << run.relaxationReason << "), " << run.solves << " LMI solves\n";
  for (const auto& note : run.notes) std::cout << "retry: " << note << "\n";
  pipeline::printStep(std::cout, "step 1 (controller K)", design.step1);
  if (design.step1.ok()) pipeline::printStep(std::cout, "step 2 (observer L)", design.step2);
  if (!design.solved()) {
    const synth::StepOutcome& failed = design.step1.ok() ? design.step2 : design.step1;
    std::cerr << "obsctl synth: " << spec.path << ": " << (design.step1.ok() ? "step 2 (observer)" : "step 1 (controller)")
              << " found no gains: " << failed.solve.message << "\n";
    return exit_code::notCertified;
  }
  if (spec.design.noiseAmplitude > 0 && forRate)
    throw InputError(spec.path, "design.noise_amplitude", "designs the continuous observer; design.loop is \"sampled\"");
  if (spec.design.noiseAmplitude > 0)
    if (const std::string why = bounds::verticesNotCovered(spec, poly); !why.empty())
      throw InputError(spec.path, "design.noise_amplitude", "needs the vertex enumeration: " + why);
  if (spec.design.noiseAmplitude > 0) {
    // The observer again, with the noise in its polytope; kept only when proven.
    std::string message;
    const auto noisy = bounds::designObserverForNoise(spec, poly, design.K, design.cost.Mplus, spec.design.noiseAmplitude,
                                                      sdp, options, message);
    if (!noisy) {
      std::cerr << "obsctl synth: " << spec.path << ": design.noise_amplitude = " << spec.design.noiseAmplitude
                << ": step 2 with the noise found no gains: " << message << "\n";
      return exit_code::notCertified;
    }
    run.design.L = noisy->L;
    run.design.Pc = noisy->Pc;
    run.design.P0 = noisy->P0;
    run.design.costBound = noisy->costBound;
    const verify::CostTerms cost{design.cost.M, design.cost.Mplus, spec.design.decayRate};
    run.augmented = verify::certifyAugmented(poly, cost, design.K, run.design.L, run.design.Pc, run.design.P0,
                                             spec.design.verifyMargin);
    std::cout << "step 2 again with noise amplitude " << spec.design.noiseAmplitude
              << " in the polytope (y alone, and y and f): L replaced\n";
    lap("design.noise_amplitude (step 2 again)");
  }
  const verify::Certificate& augmented = run.augmented;
  std::cout << "K = " << pipeline::formatMatrix(design.K) << "  (||K|| = " << design.K.operatorNorm() << ", bound " << spec.design.maxGainK << ")\n";
  std::cout << "L = " << pipeline::formatMatrix(design.L) << "  (||L|| = " << design.L.operatorNorm() << ", bound " << spec.design.maxGainL << ")\n";
  if (!forRate)
    std::cout << "cost bound J <= x0^T Pc x0 + e0^T P0 e0 = " << design.costBound << (poly.regional ? " (regional)" : "") << "\n";
  std::cout << "continuous certificate:\n";
  pipeline::printCertificate(std::cout, augmented, common.verbose);
  if (!forRate && !augmented.certified) {
    std::cerr << "obsctl synth: " << spec.path << ": the gains did not verify; nothing written\n";
    return exit_code::notCertified;
  }
  const std::vector<std::string> overBound = pipeline::gainBoundViolations(spec, design.K, design.L);
  if (!overBound.empty()) {
    std::cerr << "obsctl synth: " << spec.path << ": " << overBound.front()
              << " (the solver meets the bound only to its tolerance); nothing written\n";
    return exit_code::notCertified;
  }
  // What the certificate relies on without proof travels with the gains: gains.json
  // carries it ("caveats"), and so does the header's banner.
  for (const std::string& caveat : poly.warnings) std::cout << "CAVEAT: " << caveat << "\n";

  // The loop the firmware runs, side by side with the continuous certificate above. Its
  // verdict goes into gains.json, where the firmware build refuses an uncertified rate.
  const sampled::SampledVerdict sampledVerdict =
      sampled::checkSampled(spec, poly, design.K, design.L, design.cost.Mplus, sdp, options, false, false);
  lap("sampled certificate and rate range");
  sampled::printSampled(std::cout, sampledVerdict, common.verbose);
  std::cout << "continuous: " << (augmented.certified ? "CERTIFIED" : "NOT certified") << "; " << sampled::sampledSummary(sampledVerdict)
            << "\n";
  if (forRate && !sampledVerdict.certifiedAtRate()) {
    std::cerr << "obsctl synth: " << spec.path << ": the design for the sampled loop did not verify at " << spec.firmware.rateHz
              << " Hz; nothing written\n";
    return exit_code::notCertified;
  }

  Eigen::VectorXd peaks;
  std::optional<codegen::FirmwareBuild> build;
  try {
    // A fixed-point build's formats are sized from the double reference of every scenario.
    if (spec.firmware.arithmetic == "fixed") {
      peaks = codegen::fixedPointPeaks(spec, design.K, design.L);
      for (Eigen::Index k = 0; k < peaks.size(); ++k)
        if (!codegen::fixedPointPeakFits(peaks(k))) {
          std::cerr << "obsctl synth: " << spec.path << ": firmware.arithmetic = \"fixed\": the loop at " << spec.firmware.rateHz
                    << " Hz reaches " << peaks(k) << " in the double reference, which no fixed-point format holds ("
                    << sampled::sampledSummary(sampledVerdict) << "); nothing written\n";
          return exit_code::notCertified;
        }
    }
    if (peaks.size()) lap("fixed-point peaks (compiled reference)");
    build = codegen::renderFirmwareBuild(spec, design.K, design.L, peaks.size() ? &peaks : nullptr, poly.warnings);
    lap("header and firmware.json rendered");
  } catch (const reference::CompileError& e) {
    std::cerr << "obsctl synth: " << spec.path << ": the reference that sizes the fixed-point formats: " << e.what() << "\n";
    return exit_code::internal;
  }
  std::optional<verify::RationalMatrix> commonP = verify::RationalMatrix();
  const std::vector<bounds::ScenarioBound> fixedBounds =
      bounds::fixedPointBounds(spec, poly, design.K, design.L, peaks, sdp, options, &*commonP);
  if (commonP->rows() == 0) commonP.reset();
  lap("fixed-point ultimate bounds");
  bounds::printFixedPointBounds(std::cout, spec, fixedBounds, peaks);
  const bounds::NoiseReport noise =
      bounds::noiseVerdicts(spec, poly, design.K, design.L, commonP ? &*commonP : nullptr, sdp, options);
  lap("noise verdicts and largest amplitudes");
  bounds::printNoiseReport(std::cout, spec, noise);
  std::optional<bounds::ProvenRegion> region;
  if (spec.box) {
    region = bounds::provenRegion(spec, poly, design.K, design.L, design.Pc, design.P0, augmented.certified, sdp, options);
    lap("proven regions");
    bounds::printRegion(std::cout, *region);
  }
  const std::string json =
      io::gainsJson(spec, run, &sampledVerdict, bounds::loopBoundsJson(spec, fixedBounds, peaks, &noise, region ? &*region : nullptr));
  std::error_code made;
  std::filesystem::create_directories(outDir, made);
  if (made) throw std::runtime_error(outDir + ": cannot create directory: " + made.message());
  // The header and firmware.json render the same build of the same gains as gains.json:
  // all three land, or none.
  std::vector<std::pair<std::string, std::string>> files{{outDir + "/obsctl_gains.h", build->header},
                                                         {outDir + "/gains.json", json},
                                                         {outDir + "/firmware.json", io::firmwareJson(build->firmware)}};
  if (!edits.empty()) files.emplace_back(outDir + "/spec.toml", editedText);
  writeFilesTogether(files);
  lap("files written");
  std::cout << "wrote " << outDir << "/gains.json, " << outDir << "/obsctl_gains.h and " << outDir << "/firmware.json"
            << (edits.empty() ? "" : " (and the edited spec, " + outDir + "/spec.toml)") << "\n";
  if (summary != nullptr)
    *summary = SynthSummary{design.K, design.L, design.costBound, augmented.minRelativeMargin,
                            static_cast<int>(augmented.vertices.size()), clock.phases()};
  return exit_code::ok;
}

}  // namespace obsctl::cli
