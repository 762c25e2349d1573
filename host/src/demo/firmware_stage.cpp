#include "demo/firmware_stage.hpp"

#include <cmath>
#include <filesystem>
#include <ostream>

#include "demo/gnuplot.hpp"
#include "demo/plots.hpp"
#include "io/gains_file.hpp"
#include "reference/discrete_reference.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::demo {

namespace fs = std::filesystem;

bool FirmwareStage::clean() const {
  for (const ScenarioResult& r : scenarios)
    if (!r.clean()) return false;
  return !scenarios.empty();
}

FirmwareStage runFirmwareStage(const FirmwareStageOptions& o, std::ostream& out) {
  if (!(std::isfinite(o.seconds) && o.seconds > 0.0))
    throw InputError("command line", "--seconds", "must be a positive finite number of seconds");
  // Before anything long: without gnuplot the job cannot finish.
  const std::optional<Gnuplot> gnuplot = findGnuplot();
  if (!gnuplot) throw PlotError("gnuplot not found on PATH (Debian: apt-get install gnuplot-nox; see scripts/install-deps.sh)");
  if (!fs::exists(o.elf)) throw InputError(o.elf, "", "no such firmware ELF (build the target obsctl_firmware)");
  const fs::path gen = fs::path(o.elf).parent_path() / "gen";
  const std::string gainsPath = (gen / "gains.json").string(), headerPath = (gen / "obsctl_gains.h").string();
  for (const std::string& f : {gainsPath, headerPath, (gen / "firmware.json").string()})
    if (!fs::exists(f)) throw InputError(f, "", "missing: the firmware build writes it beside the ELF");

  FirmwareStage stage;
  stage.sameGainsAsSynth = !o.synthHeader.empty() && fs::exists(o.synthHeader) && readFile(o.synthHeader) == readFile(headerPath);
  out << "  firmware " << o.elf << ", gains " << gainsPath << "\n"
      << "  its obsctl_gains.h is " << (stage.sameGainsAsSynth ? "byte for byte the one synthesised above"
                                                                : "NOT the one synthesised above: the runs use the firmware's")
      << "\n  plots with gnuplot " << gnuplot->program << " (terminal " << gnuplot->terminal << ")\n";

  const Spec spec = loadSpec(o.specPath);
  const io::Gains gains = io::readGains(gainsPath, spec.n(), spec.m(), spec.p());
  const reference::DiscreteReference refDouble(spec, gains.K, gains.L, reference::Precision::Double);
  // The host build of the firmware's own step, which the chip must match bit for bit.
  const reference::DiscreteReference refFloat(
      spec, gains.K, gains.L,
      spec.firmware.arithmetic == "fixed" ? reference::Precision::Fixed : reference::Precision::Float);

  ScenarioOptions so;
  so.elf = o.elf;
  so.firmwarePath = (gen / "firmware.json").string();
  so.seconds = o.seconds;
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s) {
    const std::string name = noiseScenarios()[s].name;
    const std::string dir = (fs::path(o.outDir) / name).string();
    ScenarioResult r = runScenario(spec, static_cast<int>(s), so, refDouble, refFloat, dir);
    PlotInput plot;
    plot.dir = dir;
    plot.specName = spec.name;
    plot.scenario = name;
    plot.n = spec.n();
    plot.pins = r.pins;
    r.plots = writePlots(*gnuplot, plot);
    out << "  " << name << ": " << r.firmwareRows << " samples, " << (r.clean() ? "clean" : "NOT clean")
        << (r.firmware.stopReason.empty() ? "" : " (" + r.firmware.stopReason + ")") << ", " << r.plots.size()
        << " plots -> " << dir << "\n";
    stage.scenarios.push_back(std::move(r));
  }
  return stage;
}

}  // namespace obsctl::demo
