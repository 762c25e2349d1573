#include "demo/scenario_run.hpp"

#include <cmath>
#include <filesystem>

#include "spec/noise_scenarios.hpp"
#include "run/commands.hpp"
#include "run/compare.hpp"
#include "run/firmware_run.hpp"
#include "run/pins_csv.hpp"
#include "spec/input_error.hpp"
#include "spec/limits.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::demo {

bool ScenarioResult::clean() const {
  return !firmware.crashed && firmware.corrupt == 0 && firmware.seqGaps == 0 && firmware.overruns == 0;
}

namespace {

run::Command command(const std::string& text) { return run::parseCommand(text, "demo"); }

}  // namespace

ScenarioResult runScenario(const Spec& spec, int scenario, const ScenarioOptions& options,
                           const reference::DiscreteReference& refDouble,
                           const reference::DiscreteReference& refFloat, const std::string& dir) {
  ScenarioResult r;
  r.name = noiseScenarios().at(static_cast<std::size_t>(scenario)).name;
  r.dir = dir;
  std::filesystem::create_directories(dir);

  // As the reference starts: the scenario at phase 0, the loop at x0, xhat0, step 0.
  run::FirmwareRunOptions fo;
  fo.elf = options.elf;
  fo.seconds = options.seconds;
  fo.firmwarePath = options.firmwarePath;
  fo.commands = {command("scenario=" + r.name), command("reset"), command("start")};
  fo.tracePins = true;
  const run::FirmwareRun fw = run::runFirmware(fo);
  trajectory::writeCsv(dir + "/firmware.csv", fw.trajectory);
  run::writePinsCsv(dir + "/pins.csv", fw.pins);
  r.firmware = fw.summary;
  r.firmwareRows = fw.trajectory.samples.size();
  for (const run::PinSeries& p : fw.pins) r.pins.emplace_back(p.pin, p.label);

  const double stepsD = std::round(options.seconds * spec.firmware.rateHz);
  if (!(stepsD >= 1.0 && stepsD <= limits::kMaxSteps))
    throw InputError("command line", "--seconds",
                     "gives " + std::to_string(stepsD) + " steps; needs 1 .. " + std::to_string(static_cast<long>(limits::kMaxSteps)));
  const auto steps = static_cast<std::uint32_t>(stepsD);
  const auto decimation = static_cast<std::uint32_t>(spec.firmware.decimation);
  const trajectory::Trajectory dbl = refDouble.run(scenario, steps, decimation);
  trajectory::Trajectory flt = refFloat.run(scenario, steps, decimation);
  // The chip sends floats: a fixed-point step's exact values (raw * 2^-frac, in double)
  // rounded once to float, as the chip rounds them (a float step's already are floats).
  for (trajectory::Sample& smp : flt.samples)
    for (std::vector<double>* v : {&smp.x, &smp.xhat, &smp.u, &smp.y})
      for (double& d : *v) d = static_cast<float>(d);
  trajectory::writeCsv(dir + "/reference.csv", dbl);
  trajectory::writeCsv(dir + "/reference_float.csv", flt);

  if (fw.trajectory.samples.empty()) return r;  // nothing to compare; clean() says why
  const run::Comparison vsFloat = run::compareTrajectories(flt, fw.trajectory, 0.0, "reference_float.csv", "firmware.csv");
  r.matchedFloat = vsFloat.matched;
  r.bitIdentical = vsFloat.matched > 0;
  for (const run::SignalError& s : vsFloat.signals) {
    r.maxAbsVsFloat = std::max(r.maxAbsVsFloat, s.maxAbsError);
    if (s.maxAbsError != 0.0) r.bitIdentical = false;
  }
  const run::Comparison vsDouble = run::compareTrajectories(dbl, fw.trajectory, 0.0, "reference.csv", "firmware.csv");
  for (const run::SignalError& s : vsDouble.signals)
    if (r.worstSignal.empty() || s.relativeError > r.worstRelative) {
      r.worstSignal = s.name;
      r.worstRelative = s.relativeError;
    }
  return r;
}

}  // namespace obsctl::demo
