// obsctl simavr: thin front end over run::runFirmware; options -> run -> files -> verdict.
#include <cmath>
#include <iostream>
#include <set>
#include <sstream>
#include <utility>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "spec/run_length.hpp"
#include "protocol/obsctl_protocol.h"
#include "run/firmware_run.hpp"
#include "run/pins_csv.hpp"
#include "run/pty_bridge.hpp"
#include "serial/stop_signals.hpp"
#include "spec/input_error.hpp"
#include "spec/limits.hpp"
#include "trajectory/trajectory.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::cli {

namespace {

run::FirmwareRunOptions toRunOptions(const SimavrOptions& o) {
  checkSeconds(o.seconds);
  if (!(o.resistanceOhm > 0 && std::isfinite(o.resistanceOhm))) throw InputError("command line", "--rc-r", "must be positive and finite");
  if (!(o.capacitanceF > 0 && std::isfinite(o.capacitanceF))) throw InputError("command line", "--rc-c", "must be positive and finite");
  if (!(o.pinsInterval > 0 && std::isfinite(o.pinsInterval)))
    throw InputError("command line", "--pins-interval", "must be positive and finite");
  // The RC filter keeps every output point: seconds / interval of them per pin.
  if (!(o.seconds / o.pinsInterval <= limits::kMaxPinRows)) {
    std::ostringstream why;
    why << "gives " << o.seconds / o.pinsInterval << " rows per pin over --seconds " << o.seconds << "; at most "
        << limits::kMaxPinRows << " (raise --pins-interval)";
    throw InputError("command line", "--pins-interval", why.str());
  }
  if (o.rateHz < 0 || !std::isfinite(o.rateHz)) throw InputError("command line", "--rate", "must be positive");
  run::FirmwareRunOptions r;
  r.elf = o.elf;
  r.seconds = o.seconds;
  if (!o.firmwarePath.empty()) r.firmwarePath = o.firmwarePath;
  if (o.rateHz > 0) r.rateHz = o.rateHz;
  // The firmware boots stopped: without --send the run starts it (after --scenario).
  if (!o.scenario.empty()) {
    link::Command c;
    c.text = "scenario=" + o.scenario;
    c.type = OBSCTL_PROTO_MSG_SET_SCENARIO;
    c.payload = {link::parseScenario(o.scenario, "--scenario")};
    r.commands.push_back(c);
  }
  for (const std::string& s : o.send) r.commands.push_back(link::parseCommand(s));
  if (o.send.empty()) r.commands.push_back(link::parseCommand("start"));
  r.tracePins = !o.pinsCsvPath.empty();
  r.vcd = !o.vcdPath.empty();
  r.rc.resistanceOhm = o.resistanceOhm;
  r.rc.capacitanceF = o.capacitanceF;
  r.outputInterval = o.pinsInterval;
  return r;
}

// The firmware on a pseudo-terminal until --seconds or SIGINT/SIGTERM; the client (obsctl
// log, obsctl hil) sends the commands and keeps the data.
int runPty(const SimavrOptions& o) {
  const std::pair<bool, const char*> clientJobs[] = {
      {!o.csvPath.empty(), "--csv"},    {!o.pinsCsvPath.empty(), "--pins-csv"}, {!o.vcdPath.empty(), "--vcd"},
      {!o.send.empty(), "--send"},      {!o.scenario.empty(), "--scenario"},    {!o.tolerate.empty(), "--tolerate"}};
  for (const auto& [given, name] : clientJobs)
    if (given)
      throw InputError("command line", name, "does not go with --pty: the program on the pty sends the commands and "
                                             "logs (obsctl log --port PTY)");
  run::PtyBridgeOptions b;
  b.elf = o.elf;
  if (o.secondsGiven) {
    checkSeconds(o.seconds);
    b.seconds = o.seconds;
  }
  if (!(o.ptySlice >= 1e-6 && o.ptySlice <= 1.0)) throw InputError("command line", "--pty-slice", "must be in 1e-06 .. 1 simulated seconds");
  b.sliceSeconds = o.ptySlice;
  run::PtyBridge bridge(b);
  // Handlers before the path goes out: a script that reads it may signal at once.
  serial::StopSignals stopSignals;
  std::cout << "pty: " << bridge.path() << std::endl;
  const run::PtyBridgeSummary s = bridge.run([] { return serial::StopSignals::requested(); });
  std::cout << run::formatSummary(s) << std::endl;
  if (s.crashed) {
    std::cerr << "obsctl simavr: the firmware stopped: " << s.stopReason << "\n";
    return exit_code::internal;
  }
  return exit_code::ok;
}

}  // namespace

int runSimavr(const SimavrOptions& options, const CommonOptions& /*common*/) {
  if (options.pty) return runPty(options);
  std::set<std::string> tolerated;
  for (const std::string& t : options.tolerate) {
    if (t != "crash" && t != "corrupt" && t != "overrun")
      throw InputError("--tolerate", t, "expected crash, corrupt or overrun");
    tolerated.insert(t);
  }
  run::FirmwareRunOptions runOptions = toRunOptions(options);
  // Ctrl-C (or SIGTERM) ends the run between chunks; what was logged is still written.
  serial::StopSignals stopSignals;
  runOptions.stopRequested = [] { return serial::StopSignals::requested(); };

  run::FirmwareRun result;
  try {
    result = run::runFirmware(runOptions, [](const run::CommandReply& r) {
      // Flushed: a long run's replies are how one sees it started.
      std::cout << "t=" << r.t << " s  " << r.command << " -> " << r.reply.value_or("no reply") << std::endl;
    });
  } catch (const run::RunFailure& e) {
    // The ELF is the input: one that does not answer PING is not an obsctl firmware.
    std::cerr << "obsctl simavr: " << e.what() << "\n";
    return exit_code::badInput;
  }
  if (result.stopped)
    std::cerr << "obsctl simavr: " << (serial::StopSignals::received() == SIGTERM ? "SIGTERM" : "SIGINT")
              << ": stopped at t=" << result.summary.simulatedSeconds << " s of simulated time; writing what was logged\n";

  // A command refused for its argument is bad input: the run is not the one asked for, and
  // nothing is written. Any other NAK is the link's or the firmware's fault, reported below.
  for (const run::CommandReply& r : result.replies)
    if (r.refused && r.nakReason == OBSCTL_PROTO_NAK_BAD_ARGUMENT) {
      std::cerr << "obsctl simavr: the firmware refused '" << r.command << "': " << r.reply.value_or("NAK")
                << "; nothing written\n";
      return exit_code::badInput;
    }

  // Files first: a failed run's data is what one looks at to see why.
  if (!options.csvPath.empty()) trajectory::writeCsv(options.csvPath, result.trajectory);
  if (!options.pinsCsvPath.empty()) run::writePinsCsv(options.pinsCsvPath, result.pins);
  if (!options.vcdPath.empty()) writeFileAtomically(options.vcdPath, result.vcd);

  const run::RunSummary& s = result.summary;
  std::cout << run::formatSummary(s) << "\n";
  int code = exit_code::ok;
  const auto fail = [&](const char* what, const std::string& why) {
    if (tolerated.count(what)) return;
    std::cerr << "obsctl simavr: " << why << " (--tolerate " << what << " to accept)\n";
    code = exit_code::internal;
  };
  for (const run::CommandReply& r : result.replies)
    if (r.refused) {
      std::cerr << "obsctl simavr: the firmware refused '" << r.command << "': " << r.reply.value_or("NAK") << "\n";
      code = exit_code::internal;
    }
  if (s.crashed) fail("crash", "the firmware stopped: " + s.stopReason);
  if (s.corrupt > 0) fail("corrupt", std::to_string(s.corrupt) + " corrupt frame(s)");
  if (s.overruns > 0) fail("overrun", std::to_string(s.overruns) + " overrun(s)");
  return code;
}

}  // namespace obsctl::cli
