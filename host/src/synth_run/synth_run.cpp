#include "synth_run/synth_run.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bounds/bounds_text.hpp"
#include "bounds/loop_analysis.hpp"
#include "bounds/loop_vertices.hpp"
#include "bounds/noise_design.hpp"
#include "bounds/region.hpp"
#include "codegen/firmware_build.hpp"
#include "codegen/fixed_point_writer.hpp"
#include "io/gains_file.hpp"
#include "pipeline/design_run.hpp"
#include "pipeline/gain_bounds.hpp"
#include "reference/c_compiler.hpp"
#include "sampled_check/relaxed_check.hpp"
#include "sampled_check/sampled_check.hpp"
#include "sampled_check/sampled_text.hpp"
#include "spec/input_error.hpp"
#include "synth_run/synth_text.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::synth_run {

namespace {

// What every stage works on, and the clock each one laps when it ends.
struct Stages {
  const Spec& spec;
  const Polytope& poly;
  const solver::SdpSolver& sdp;
  const solver::SdpOptions& options;
  std::ostream& out;
  bool verbose;
  std::function<void(const char*)> lap;
  bool forRate() const { return spec.design.loop == "sampled"; }
};

// An error in the edited spec is placed in the edited text (spec.toml), not the file.
Spec loadEdited(const SynthRequest& request, std::string& editedText) {
  if (request.edits.empty()) return loadSpec(request.specPath);
  editedText = editedSpecText(readSpecText(request.specPath), request.specPath, request.edits);
  return parseSpec(editedText, request.specPath + " with --set");
}

void checkDesignKeys(const Spec& spec) {
  if (spec.design.loop == "sampled" && spec.firmware.integrator != "euler")
    throw InputError(spec.path, "design.loop", "\"sampled\" designs for the Euler loop; firmware.integrator is \"" +
                                                   spec.firmware.integrator + "\"");
}

// design.noise_amplitude > 0: the observer again, with the noise in its polytope, kept only
// when proven. Empty when the design stands, else why it is refused.
std::string observerForNoise(const Stages& s, pipeline::DesignRun& run) {
  const Spec& spec = s.spec;
  if (spec.design.noiseAmplitude <= 0) return {};
  if (s.forRate()) throw InputError(spec.path, "design.noise_amplitude", "designs the continuous observer; design.loop is \"sampled\"");
  if (const std::string why = bounds::verticesNotCovered(spec, s.poly); !why.empty())
    throw InputError(spec.path, "design.noise_amplitude", "needs the vertex enumeration: " + why);
  synth::Synthesis& design = run.design;
  std::string message;
  const auto noisy = bounds::designObserverForNoise(spec, s.poly, design.K, design.cost.Mplus, spec.design.noiseAmplitude,
                                                    s.sdp, s.options, message);
  if (!noisy) {
    std::ostringstream why;
    why << spec.path << ": design.noise_amplitude = " << spec.design.noiseAmplitude
        << ": step 2 with the noise found no gains: " << message;
    return why.str();
  }
  design.L = noisy->L;
  design.Pc = noisy->Pc;
  design.P0 = noisy->P0;
  design.costBound = noisy->costBound;
  const verify::CostTerms cost{design.cost.M, design.cost.Mplus, spec.design.decayRate};
  run.augmented = verify::certifyAugmented(s.poly, cost, design.K, design.L, design.Pc, design.P0, spec.design.verifyMargin);
  s.out << "step 2 again with noise amplitude " << spec.design.noiseAmplitude
        << " in the polytope (y alone, and y and f): L replaced\n";
  s.lap("design.noise_amplitude (step 2 again)");
  return {};
}

Eigen::MatrixXd continuousLyapunov(const Spec& spec, const synth::Synthesis& design) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * spec.n(), 2 * spec.n());
  P.topLeftCorner(spec.n(), spec.n()) = design.Pc;
  P.bottomRightCorner(spec.n(), spec.n()) = design.P0;
  return P;
}

// The loop the firmware runs, side by side with the continuous certificate. Its verdict
// goes into gains.json, where the firmware build refuses an uncertified rate.
sampled::SampledVerdict sampledLoop(const Stages& s, const pipeline::DesignRun& run, const Eigen::MatrixXd& continuousP) {
  const synth::Synthesis& design = run.design;
  const sampled::SampledVerdict verdict =
      sampled::checkSampled(s.spec, s.poly, design.K, design.L, design.cost.Mplus, s.sdp, s.options, false, false, &continuousP);
  s.lap("sampled certificate and rate range");
  sampled::printSampled(s.out, verdict, s.verbose);
  s.out << "continuous: " << (run.augmented.certified ? "CERTIFIED" : "NOT certified") << "; " << sampled::sampledSummary(verdict)
        << "\n";
  return verdict;
}

// A fixed-point build's formats are sized from the double loop of every scenario, run in
// process (codegen/double_loop.hpp), bit for bit the compiled double reference. Empty
// peaks for a float build; a refusal when a peak fits no format.
std::string fixedPointPeaks(const Stages& s, const synth::Synthesis& design, const sampled::SampledVerdict& verdict,
                            Eigen::VectorXd& peaks) {
  const Spec& spec = s.spec;
  if (spec.firmware.arithmetic != "fixed") return {};
  peaks = codegen::fixedPointPeaks(spec, design.K, design.L);
  for (Eigen::Index k = 0; k < peaks.size(); ++k)
    if (!codegen::fixedPointPeakFits(peaks(k))) {
      std::ostringstream why;
      why << spec.path << ": firmware.arithmetic = \"fixed\": the loop at " << spec.firmware.rateHz << " Hz reaches "
          << peaks(k) << " in the double reference, which no fixed-point format holds (" << sampled::sampledSummary(verdict)
          << "); nothing written";
      return why.str();
    }
  s.lap("fixed-point peaks (double loop, in process)");
  return {};
}

// What is proven beyond convergence about the loop the chip runs, printed, as gains.json's
// members. On the relaxation, the clean loop's decay is proven on the relaxation too.
std::string loopBounds(const Stages& s, const pipeline::DesignRun& run, const Eigen::MatrixXd& continuousP,
                       const sampled::SampledVerdict& verdict, const Eigen::VectorXd& peaks) {
  const Spec& spec = s.spec;
  const synth::Synthesis& design = run.design;
  std::optional<bounds::RelaxedDecay> relaxedDecay;
  if (verdict.relaxation != "vertices" && spec.firmware.arithmetic == "fixed") {
    const sampled::RelaxedDecayProof d =
        sampled::relaxedDecay(spec, s.poly, design.K, design.L, design.cost.Mplus, &continuousP, verdict, s.sdp, s.options);
    if (d.proven) relaxedDecay = bounds::RelaxedDecay{verify::RationalMatrix::fromDouble(d.P), mpq_class(d.rho)};
  }
  std::optional<verify::RationalMatrix> commonP = verify::RationalMatrix();
  const std::vector<bounds::ScenarioBound> fixedBounds = bounds::fixedPointBounds(
      spec, s.poly, design.K, design.L, peaks, s.sdp, s.options, &*commonP, relaxedDecay ? &*relaxedDecay : nullptr);
  if (commonP->rows() == 0) commonP.reset();
  s.lap("fixed-point ultimate bounds");
  bounds::printFixedPointBounds(s.out, spec, fixedBounds, peaks);
  const bounds::NoiseReport noise =
      bounds::noiseVerdicts(spec, s.poly, design.K, design.L, commonP ? &*commonP : nullptr, s.sdp, s.options);
  s.lap("noise verdicts and largest amplitudes");
  bounds::printNoiseReport(s.out, spec, noise);
  std::optional<bounds::ProvenRegion> region;
  if (spec.box) {
    region = bounds::provenRegion(spec, s.poly, design.K, design.L, design.Pc, design.P0, run.augmented.certified, s.sdp, s.options);
    s.lap("proven regions");
    bounds::printRegion(s.out, *region);
  }
  return bounds::loopBoundsJson(spec, fixedBounds, peaks, &noise, region ? &*region : nullptr);
}

// The header and firmware.json render the same build of the same gains as gains.json:
// all three land, or none.
void writeOutputs(const SynthRequest& request, const std::string& editedText, const codegen::FirmwareBuild& build,
                  const std::string& gainsJson) {
  const std::string& dir = request.outDir;
  std::error_code made;
  std::filesystem::create_directories(dir, made);
  if (made) throw std::runtime_error(dir + ": cannot create directory: " + made.message());
  std::vector<std::pair<std::string, std::string>> files{{dir + "/obsctl_gains.h", build.header},
                                                         {dir + "/gains.json", gainsJson},
                                                         {dir + "/firmware.json", io::firmwareJson(build.firmware)}};
  if (!request.edits.empty()) files.emplace_back(dir + "/spec.toml", editedText);
  writeFilesTogether(files);
}

}  // namespace

SynthResult synthesize(const SynthRequest& request, std::ostream& out) {
  util::PhaseClock clock;
  SynthResult result;
  const auto stop = [&](SynthStatus status, std::string why) {
    result.status = status;
    result.refusal = std::move(why);
    result.phases = clock.phases();
    return result;
  };
  std::string editedText;
  const Spec spec = loadEdited(request, editedText);
  const Polytope poly = buildPolytope(spec);
  const auto csdp = solver::makeCsdpSolver();
  const solver::CountingSolver counted(*csdp);
  solver::SdpOptions options;
  options.verbose = request.verbose;
  const Stages s{spec, poly, counted, options, out, request.verbose,
                 [&](const char* phase) { clock.lap(phase, counted.solves()); }};
  s.lap("spec and polytope");

  printSpecAndPolytope(out, spec, poly);
  checkDesignKeys(spec);
  pipeline::DesignRun run =
      s.forRate() ? pipeline::designForRate(spec, poly, counted, options) : pipeline::designAndCertify(spec, poly, counted, options);
  s.lap("design (steps 1 and 2, exact check)");
  printDesign(out, spec, run, s.forRate());
  if (!run.design.solved()) return stop(SynthStatus::notCertified, noGainsReason(spec, run.design));
  if (std::string why = observerForNoise(s, run); !why.empty()) return stop(SynthStatus::notCertified, why);
  const synth::Synthesis& design = run.design;
  printGains(out, spec, poly, run, s.forRate(), request.verbose);
  if (!s.forRate() && !run.augmented.certified)
    return stop(SynthStatus::notCertified, spec.path + ": the gains did not verify; nothing written");
  if (const std::vector<std::string> over = pipeline::gainBoundViolations(spec, design.K, design.L); !over.empty())
    return stop(SynthStatus::notCertified,
                spec.path + ": " + over.front() + " (the solver meets the bound only to its tolerance); nothing written");
  // What the certificate relies on without proof travels with the gains: gains.json
  // carries it ("caveats"), and so does the header's banner.
  for (const std::string& caveat : poly.warnings) out << "CAVEAT: " << caveat << "\n";

  const Eigen::MatrixXd continuousP = continuousLyapunov(spec, design);
  const sampled::SampledVerdict verdict = sampledLoop(s, run, continuousP);
  if (s.forRate() && !verdict.certifiedAtRate()) {
    std::ostringstream why;
    why << spec.path << ": the design for the sampled loop did not verify at " << spec.firmware.rateHz << " Hz; nothing written";
    return stop(SynthStatus::notCertified, why.str());
  }

  Eigen::VectorXd peaks;
  std::optional<codegen::FirmwareBuild> build;
  try {
    if (std::string why = fixedPointPeaks(s, design, verdict, peaks); !why.empty()) return stop(SynthStatus::notCertified, why);
    build = codegen::renderFirmwareBuild(spec, design.K, design.L, peaks.size() ? &peaks : nullptr, poly.warnings);
    s.lap("header and firmware.json rendered");
  } catch (const reference::CompileError& e) {
    return stop(SynthStatus::internal, spec.path + ": the reference that sizes the fixed-point formats: " + e.what());
  }
  const std::string boundsJson = loopBounds(s, run, continuousP, verdict, peaks);

  writeOutputs(request, editedText, *build, io::gainsJson(spec, run, &verdict, boundsJson));
  s.lap("files written");
  const std::string& dir = request.outDir;
  out << "wrote " << dir << "/gains.json, " << dir << "/obsctl_gains.h and " << dir << "/firmware.json"
      << (request.edits.empty() ? "" : " (and the edited spec, " + dir + "/spec.toml)") << "\n";
  result.K = design.K;
  result.L = design.L;
  result.costBound = design.costBound;
  result.minRelativeMargin = run.augmented.minRelativeMargin;
  result.vertices = static_cast<int>(run.augmented.vertices.size());
  return stop(SynthStatus::written, {});
}

}  // namespace obsctl::synth_run
