// obsctl hil: the plant integrated on the host in double, closed over a link with
// firmware/hil (make -f Makefile.avr HIL=1), in HIL timing (docs/hil.md). Writes the
// trajectory CSV of every other command plus a timing CSV, and reports missed deadlines
// on both sides; any missed deadline or lost frame fails the run unless --allow-missed.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/run_length.hpp"
#include "scope/scope_session.hpp"
#include "hil/hil_loop.hpp"
#include "hil/link_chip.hpp"
#include "cli/port_errors.hpp"
#include "hil/serial_link.hpp"
#include "hil/simavr_link.hpp"
#include "hil/timing_csv.hpp"
#include "io/gains_file.hpp"
#include "reference/c_compiler.hpp"
#include "codegen/host_reference.hpp"
#include "reference/hil_halves.hpp"
#include "run/firmware_run.hpp"
#include "spec/input_error.hpp"
#include "spec/noise_scenarios.hpp"
#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::cli {

namespace {

std::unique_ptr<hil::Link> openLink(const HilOptions& options, double* cpuHz) {
  if (!options.simavrElf.empty()) {
    auto link = std::make_unique<hil::SimavrLink>(options.simavrElf);
    *cpuHz = link->cpuHz();
    return link;
  }
  return std::make_unique<hil::SerialLink>(options.port, options.baud);
}

void printSpread(const char* what, const hil::Spread& s) {
  std::cout << "  " << what << ": ";
  if (s.count == 0) {
    std::cout << "none\n";
    return;
  }
  std::cout << std::fixed << std::setprecision(1) << "min " << s.min << " us, median " << s.median << " us, max "
            << s.max << " us over " << s.count << " steps\n";
  std::cout.unsetf(std::ios::fixed);
}

}  // namespace

int runHil(const std::string& specPath, const HilOptions& options, const CommonOptions& common) {
  (void)common;
  if (!(std::isfinite(options.seconds) && options.seconds > 0.0))
    throw InputError("command line", "--seconds", "must be a positive finite number of seconds");
  if (options.port.empty() && options.simavrElf.empty())
    throw InputError("command line", "--port", "give the chip's serial port (or --simavr ELF)");
  if (!(std::isfinite(options.cpuHz) && options.cpuHz > 0.0))
    throw InputError("command line", "--cpu-hz", "must be a positive clock frequency");

  const Spec spec = loadSpec(specPath);
  const io::Gains gains = io::readGains(options.gainsPath, spec.n(), spec.m(), spec.p());
  const int scenario = noiseScenarioIndex(options.scenario.empty() ? spec.firmware.scenario : options.scenario);
  const std::uint32_t steps = stepsFor(options.seconds, spec.firmware.rateHz);
  const obsctl_proto_dims_t dims{static_cast<std::uint8_t>(spec.n()), static_cast<std::uint8_t>(spec.m()),
                                 static_cast<std::uint8_t>(spec.p())};
  if (!OBSCTL_HIL_FITS(dims.n, dims.m, dims.p))
    throw InputError(specPath, "states", "HIL frames of this plant do not fit one protocol frame");

  std::unique_ptr<reference::DiscreteReference> plantLibrary;
  try {
    plantLibrary = std::make_unique<reference::DiscreteReference>(
        codegen::hostLoopHeader(spec, gains.K, gains.L, reference::Precision::Double), reference::Precision::Double,
        reference::LoopExtras{}, options.compiler);
  } catch (const reference::CompileError& e) {
    std::cerr << "obsctl: hil: " << e.what() << "\n";
    return exit_code::internal;
  }
  reference::PlantHalf plant(*plantLibrary, scenario);

  // The HIL firmware takes no commands mid-run: the page shows the loop, not the buttons.
  std::optional<scope::ScopeSession> scopeSession;
  try {
    scopeSession = scope::startScope(options.scope, scope::PwmModel{}, 1.0, false, std::cout);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    std::cerr << "obsctl: hil: " << e.what() << "\n";
    return exit_code::internal;
  }

  hil::HilRun run;
  std::uint64_t corrupt = 0;
  std::uint32_t rejected = 0;
  bool stopped = false;
  try {
    hil::LinkChipOptions lo;
    lo.rateHz = spec.firmware.rateHz;
    lo.cpuHz = options.cpuHz;
    std::unique_ptr<hil::Link> link = openLink(options, &lo.cpuHz);
    hil::LinkChip chip(*link, dims, lo);
    chip.handshake(spec.sha256);
    run = hil::runHil(plant, chip, spec.n(), spec.m(), spec.p(), steps, spec.firmware.rateHz, &chip,
                      scopeSession ? &scopeSession->feed() : nullptr);
    stopped = chip.stop();
    corrupt = link->corruptFrames();
    rejected = chip.rejected();
  } catch (const run::RunFailure& e) {
    std::cerr << "obsctl: hil: " << e.what() << "\n";
    return exit_code::internal;
  } catch (const serial::SerialError& e) {
    return reportPortError("hil", e);
  }

  if (scopeSession) scopeSession->feed().close();  // the page is told the run ended
  if (!options.csvPath.empty()) trajectory::writeCsv(options.csvPath, run.trajectory);
  if (!options.timingCsvPath.empty()) hil::writeTimingCsv(options.timingCsvPath, run.timing);

  const hil::HilCounts& c = run.counts;
  std::cout << "hil: " << spec.name << ", scenario " << noiseScenarios()[static_cast<std::size_t>(scenario)].name << ", "
            << c.steps << " steps at " << spec.firmware.rateHz << " Hz over "
            << (options.simavrElf.empty() ? options.port : "simavr (in process, unpaced)") << "\n";
  printSpread("round trip (chip: u out at its tick to the next y decoded)", hil::roundTripSpread(run.timing));
  printSpread("host turnaround (u received to y sent)", hil::hostTurnaroundSpread(run.timing));
  std::cout << "  missed deadlines: chip " << c.chipMissed << " (ticks without their y), host " << c.hostLate
            << " (u more than a period behind the chip's schedule); lost HIL_U " << c.lostU << "; corrupt frames " << corrupt
            << " from the chip, " << rejected << " to it (NAKed)\n";
  if (!stopped) std::cout << "  the chip did not acknowledge STOP: it may still be running\n";
  if (!options.csvPath.empty()) std::cout << "  trajectory -> " << options.csvPath << "\n";
  if (!options.timingCsvPath.empty()) std::cout << "  timing -> " << options.timingCsvPath << "\n";
  if (!stopped) return exit_code::internal;
  if ((!c.clean() || corrupt != 0 || rejected != 0) && !options.allowMissed) {
    std::cerr << "obsctl: hil: missed deadlines or lost frames (see above); --allow-missed to accept them\n";
    return exit_code::internal;
  }
  return exit_code::ok;
}

}  // namespace obsctl::cli
