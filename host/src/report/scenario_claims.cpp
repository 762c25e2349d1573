#include "report/scenario_claims.hpp"

#include <cmath>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "io/firmware_file.hpp"
#include "spec/input_error.hpp"
#include "spec/noise_scenarios.hpp"
#include "trajectory/trajectory.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::report {
namespace {

namespace fs = std::filesystem;

EstimateFacts estimate(const trajectory::Trajectory& t, int state) {
  EstimateFacts e;
  const auto i = static_cast<std::size_t>(state - 1);
  if (t.samples.empty() || i >= t.samples.front().x.size()) {
    e.initial = std::nan("");
    return e;
  }
  const auto err = [i](const trajectory::Sample& s) { return std::fabs(s.x[i] - s.xhat[i]); };
  e.initial = err(t.samples.front());
  e.seconds = t.samples.back().t;
  e.finalMax = 0.0;
  for (const auto& s : t.samples) {
    if (s.t >= 0.9 * e.seconds) e.finalMax = std::max(e.finalMax, err(s));
    if (err(s) > 0.05 * e.initial) e.settleSeconds = s.t;
  }
  return e;
}

// The generated header's comment line for this scenario ("sweep 45% on y and f, ... applied
// 450 -> 200 Hz, ..."), joined with its continuation line.
// What firmware.json says the loop applies for the scenario.
std::string appliedLine(const io::FirmwareFile& firmware, const std::string& scenario) {
  for (const io::FirmwareScenario& s : firmware.scenarios)
    if (s.name == scenario) return s.applied;
  return "";
}

std::string noiseText(const NoiseScenario& s) {
  std::string out = formatNumber(100 * s.amplitude) + " % on y" + (s.onF ? " and f" : "") + ", ";
  out += s.f0 == s.f1 ? formatNumber(s.f0) + " Hz" : formatNumber(s.f0) + " -> " + formatNumber(s.f1) + " Hz";
  return out;
}

const NoiseScenario* scenarioNamed(const std::string& name) {
  for (const NoiseScenario& s : noiseScenarios())
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace

std::string figureFileName(const FigureFacts& f) {
  return "fig" + std::to_string(f.paper->number) + "-" + f.paper->scenario + "-x" + std::to_string(f.paper->state) + ".png";
}

ScenarioFacts measureScenarios(const std::string& specPath, const std::string& elf, double seconds,
                               const PaperClaims& paper, const std::string& designHeader, const std::string& workDir,
                               std::ostream& log) {
  ScenarioFacts facts;
  facts.elf = elf;
  for (const PaperFigure& p : paper.figures)
    if (scenarioNamed(p.scenario) == nullptr)
      throw InputError(paper.path, "figure[" + std::to_string(p.number) + "].scenario", "no obsctl scenario " + p.scenario);
  demo::FirmwareStageOptions o;
  o.specPath = specPath;
  o.elf = elf;
  o.outDir = workDir;
  o.seconds = seconds;
  o.synthHeader = designHeader;
  facts.stage = demo::runFirmwareStage(o, log);
  facts.headerPath = (fs::path(elf).parent_path() / "gen" / "obsctl_gains.h").string();
  facts.gainsSource = (fs::path(elf).parent_path() / "gen" / "gains.json").string();
  const io::FirmwareFile firmware = io::readFirmwareFile((fs::path(elf).parent_path() / "gen" / "firmware.json").string());
  for (const PaperFigure& p : paper.figures) {
    FigureFacts f;
    f.paper = &p;
    for (const demo::ScenarioResult& r : facts.stage.scenarios)
      if (r.name == p.scenario) f.run = &r;
    if (f.run == nullptr) throw std::runtime_error("report: the firmware stage did not run scenario " + p.scenario);
    f.estimate = estimate(trajectory::readCsv(f.run->dir + "/firmware.csv"), p.state);
    f.applied = appliedLine(firmware, p.scenario);
    f.png = f.run->dir + "/x" + std::to_string(p.state) + ".png";
    if (!fs::exists(f.png)) throw std::runtime_error("report: no plot " + f.png);
    facts.figures.push_back(f);
  }
  return facts;
}

Section scenarioSection(const ScenarioFacts& facts, const std::string& figureDir,
                        const std::vector<std::string>& figureNames) {
  Section s;
  s.title = "The three noise scenarios, Figs. 1-3 redrawn";
  s.intro = "The firmware `" + facts.elf + "` under simavr (unpaced, cycle-exact), as `obsctl demo --elf` runs it: per "
            "scenario SET_SCENARIO, RESET, START, the samples streamed over the UART, and the host reference "
            "(common/loop compiled for the host) in float and double for the same spec and gains. The firmware "
            "carries obsctl's certified gains (`" + facts.gainsSource + "`), not the paper's: gains that fail "
            "verification are never built into firmware. Each figure is the firmware's own x_i and xhat_i.";
  s.claims.add(measuredOnly("scenarios.gains",
                            "the firmware's generated header against the one for the design of the section on obsctl's design",
                            Value::text(facts.stage.sameGainsAsSynth ? "byte for byte the same: the firmware runs that design"
                                                                     : "DIFFERENT: the firmware was built from other gains")));
  for (const FigureFacts& f : facts.figures) {
    const PaperFigure& p = *f.paper;
    const demo::ScenarioResult& r = *f.run;
    const std::string id = "fig" + std::to_string(p.number);
    const NoiseScenario* ns = scenarioNamed(p.scenario);
    const bool sameNoise = ns != nullptr && std::fabs(ns->amplitude - p.amplitude) < 1e-12 && ns->onF == p.onF &&
                           std::fabs(ns->f0 - p.f0) < 1e-9 && std::fabs(ns->f1 - p.f1) < 1e-9;
    s.claims.add(quoted(id + ".noise", "Fig. " + std::to_string(p.number) + ": the noise obsctl's scenario " + p.scenario + " adds",
                        p.quote, ns == nullptr ? Value::missing("no scenario") : Value::text(noiseText(*ns)), holdsIf(sameNoise)));
    s.claims.add(measuredOnly(id + ".applied", "what the loop applies at its rate (from the firmware's generated header)",
                              Value::text(f.applied)));
    const run::RunSummary& fw = r.firmware;
    s.claims.add(measuredOnly(id + ".run", "firmware run: samples, overruns, dropped frames, cycles per step min/median/max",
                              r.firmwareRows == 0 ? Value::missing("no samples")
                                                  : Value::text(std::to_string(r.firmwareRows) + " samples, " +
                                                                std::to_string(fw.overruns) + " overruns, " +
                                                                std::to_string(fw.dropped) + " dropped, " +
                                                                std::to_string(fw.cyclesMin) + "/" + std::to_string(fw.cyclesMedian) +
                                                                "/" + std::to_string(fw.cyclesMax) + " cycles" +
                                                                (r.clean() ? "" : " (NOT clean)"))));
    s.claims.add(measuredOnly(id + ".vs_float", "firmware against the host float reference",
                              r.matchedFloat == 0 ? Value::missing("no common steps")
                                                  : Value::text(r.bitIdentical ? "bit-identical over " + std::to_string(r.matchedFloat) + " samples"
                                                                               : "differs by up to " + formatNumber(r.maxAbsVsFloat, 3))));
    s.claims.add(measuredOnly(id + ".vs_double", "firmware against the host double reference: worst signal, max |error| / peak",
                              r.worstSignal.empty() ? Value::missing("no comparison")
                                                    : Value::text(r.worstSignal + " " + formatNumber(r.worstRelative, 3))));
    const EstimateFacts& e = f.estimate;
    const std::string xi = "x" + std::to_string(p.state);
    s.claims.add(quoted(id + ".estimate",
                        "estimation error of " + xi + ": |e(0)|, largest |e| over the last tenth of the run, last time |e| "
                        "> 5 % of |e(0)| (holds when that largest |e| is below 5 % of |e(0)|)",
                        p.quote,
                        std::isfinite(e.initial) ? Value::text(formatNumber(e.initial) + ", " + formatNumber(e.finalMax, 3) + ", " +
                                                               formatNumber(e.settleSeconds, 3) + " s (run of " +
                                                               formatNumber(e.seconds, 4) + " s)")
                                                 : Value::missing("no samples of " + xi),
                        holdsIf(e.finalMax < 0.05 * e.initial)));
  }
  for (std::size_t k = 0; k < facts.figures.size(); ++k) {
    const FigureFacts& f = facts.figures[k];
    s.body += "![Fig. " + std::to_string(f.paper->number) + " redrawn: x" + std::to_string(f.paper->state) + " and xhat" +
              std::to_string(f.paper->state) + ", scenario " + f.paper->scenario + "](" + figureDir + "/" + figureNames[k] + ")\n\n";
    s.body += "*Fig. " + std::to_string(f.paper->number) + " redrawn: scenario " + f.paper->scenario +
              ", the firmware's x" + std::to_string(f.paper->state) + " (solid) and its estimate (dashed) under simavr.*\n\n";
  }
  return s;
}

}  // namespace obsctl::report
