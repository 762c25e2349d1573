// obsctl simavr: thin front end over run::runFirmware; options -> run -> files -> verdict.
#include <iostream>
#include <utility>
#include <set>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "protocol/obsctl_protocol.h"
#include "run/firmware_run.hpp"
#include "run/pins_csv.hpp"
#include "run/pty_bridge.hpp"
#include "serial/stop_signals.hpp"
#include "spec/input_error.hpp"
#include "trajectory/trajectory.hpp"
#include "util/atomic_file.hpp"

namespace obsctl::cli {

namespace {

run::FirmwareRunOptions toRunOptions(const SimavrOptions& o) {
  if (!(o.seconds > 0)) throw InputError("--seconds", "", "must be positive");
  if (!(o.resistanceOhm > 0)) throw InputError("--rc-r", "", "must be positive");
  if (!(o.capacitanceF > 0)) throw InputError("--rc-c", "", "must be positive");
  if (!(o.pinsInterval > 0)) throw InputError("--pins-interval", "", "must be positive");
  if (o.rateHz < 0) throw InputError("--rate", "", "must be positive");
  run::FirmwareRunOptions r;
  r.elf = o.elf;
  r.seconds = o.seconds;
  if (!o.headerPath.empty()) r.headerPath = o.headerPath;
  if (o.rateHz > 0) r.rateHz = o.rateHz;
  // The firmware boots stopped: without --send the run starts it (after --scenario).
  if (!o.scenario.empty()) {
    run::Command c;
    c.text = "scenario=" + o.scenario;
    c.type = OBSCTL_PROTO_MSG_SET_SCENARIO;
    c.payload = {run::parseScenario(o.scenario, "--scenario")};
    r.commands.push_back(c);
  }
  for (const std::string& s : o.send) r.commands.push_back(run::parseCommand(s));
  if (o.send.empty()) r.commands.push_back(run::parseCommand("start"));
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
  if (o.secondsGiven) b.seconds = o.seconds;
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
  const run::FirmwareRunOptions runOptions = toRunOptions(options);

  run::FirmwareRun result;
  try {
    result = run::runFirmware(runOptions, [](const run::CommandReply& r) {
      std::cout << "t=" << r.t << " s  " << r.command << " -> " << r.reply.value_or("no reply") << "\n";
    });
  } catch (const run::RunFailure& e) {
    std::cerr << "obsctl simavr: " << e.what() << "\n";
    return exit_code::internal;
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
  if (s.crashed) fail("crash", "the firmware stopped: " + s.stopReason);
  if (s.corrupt > 0) fail("corrupt", std::to_string(s.corrupt) + " corrupt frame(s)");
  if (s.overruns > 0) fail("overrun", std::to_string(s.overruns) + " overrun(s)");
  return code;
}

}  // namespace obsctl::cli
