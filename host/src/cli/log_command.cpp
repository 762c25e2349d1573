// obsctl log: a board (or obsctl simavr --pty) over a serial port into the trajectory CSV.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <set>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"
#include "cli/port_errors.hpp"
#include "io/firmware_file.hpp"
#include "log/logger.hpp"
#include "link/sample_formats.hpp"
#include "protocol/obsctl_protocol.h"
#include "log/status_line.hpp"
#include "scope/scope_session.hpp"
#include "serial/serial_port.hpp"
#include "serial/stop_signals.hpp"
#include "spec/input_error.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::cli {

namespace {

const char* signalName(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

std::string formatLogSummary(const link::LinkCounters& c, double seconds) {
  char buf[96];
  std::snprintf(buf, sizeof buf, " in %.3f s (%.1f frames/s)", seconds,
                seconds > 0 ? static_cast<double>(c.frames) / seconds : 0.0);
  std::string s = "log: " + link::countsText(c) + buf;
  if (c.corruptAtAttach > 0)
    s += ", " + std::to_string(c.corruptAtAttach) + " partial frame(s) before the first good one ignored";
  return s;
}

}  // namespace

int runLog(const LogOptions& o, const CommonOptions& /*common*/) {
  if (o.port.empty()) throw InputError("command line", "--port", "is required");
  if (!(std::isfinite(o.seconds) && o.seconds >= 0))
    throw InputError("command line", "--seconds", "must be a positive number of seconds (0: until Ctrl-C)");
  if (!(std::isfinite(o.rateHz) && o.rateHz > 0)) throw InputError("command line", "--rate", "must be positive");
  if (!(std::isfinite(o.timeout) && o.timeout > 0)) throw InputError("command line", "--timeout", "must be positive");
  std::set<std::string> tolerated;
  for (const std::string& t : o.tolerate) {
    if (t != "corrupt" && t != "overrun" && t != "gap")
      throw InputError("--tolerate", t, "expected corrupt, overrun or gap");
    tolerated.insert(t);
  }
  std::vector<link::Command> commands;
  for (const std::string& s : o.send) commands.push_back(link::parseCommand(s));
  if (o.send.empty()) commands.push_back(link::parseCommand("start"));
  // Before the port: a missing or bad firmware.json is bad input whatever is on the line.
  if (o.firmwarePath.empty())
    throw InputError("command line", "--firmware",
                     "is required: the firmware.json of the board's firmware build, whose formats its samples are "
                     "converted with");
  const io::FirmwareFile firmware = io::readFirmwareFile(o.firmwarePath);
  const link::SampleFormats formats = link::sampleFormats(firmware);
  const double rateHz = o.rateGiven ? o.rateHz : firmware.rateHz;
  scope::PwmModel pwm;
  pwm.channels = firmware.pwm;

  // Before the port: a bad --scope-* is refused before the board is touched.
  std::optional<scope::ScopeSession> scopeSession;
  try {
    scopeSession = scope::startScope(o.scope, pwm, o.timeout + 1.0, true, std::cout);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    std::cerr << "obsctl log: " << e.what() << "\n";
    return exit_code::internal;
  }
  scope::ScopeFeed* feed = scopeSession ? &scopeSession->feed() : nullptr;

  serial::StopSignals stopSignals;
  std::optional<serial::SerialPort> port;
  try {
    port.emplace(o.port, o.baud);
  } catch (const serial::SerialError& e) {
    return reportPortError("log", e);
  }

  log::LoggerOptions loggerOptions;
  loggerOptions.rateHz = rateHz;
  loggerOptions.formats = formats;
  loggerOptions.replyTimeout = o.timeout;
  log::Logger logger(*port, loggerOptions, [] { return serial::StopSignals::requested(); });
  if (feed) logger.setSink(feed);
  log::StatusLine status(stderr, ::isatty(STDERR_FILENO) == 1);
  const auto printReply = [&](const std::string& command, const std::string& reply) {
    std::cout << "t=" << logger.elapsed() << " s  " << command << " -> " << reply << std::endl;
  };

  int code = exit_code::ok;
  bool pinged = false;
  try {
    printReply("ping", logger.ping());
    pinged = true;
    for (const link::Command& c : commands) {
      const std::optional<std::string> reply = logger.exchange(c);
      if (serial::StopSignals::requested()) break;
      if (!reply) {
        std::cerr << "obsctl log: " << o.port << ": no reply to '" << c.text << "' within " << o.timeout << " s\n";
        code = exit_code::internal;
        break;
      }
      printReply(c.text, *reply);
      if (logger.lastRefused()) {
        // A refused START would log nothing and look like a quiet board.
        std::cerr << "obsctl log: " << o.port << ": the firmware refused '" << c.text << "': " << *reply << "\n";
        code = logger.lastNakReason() == OBSCTL_PROTO_NAK_BAD_ARGUMENT ? exit_code::badInput : exit_code::internal;
        break;
      }
    }
    // The page's commands go out here, between reads, exactly as --send's do.
    const auto fromPage = [&](const std::string& text) {
      scope::CommandReply r{text, "", false, false};
      const std::optional<std::string> reply = logger.exchange(link::parseCommand(text, "command"));
      r.sent = reply.has_value();
      r.refused = reply && logger.lastRefused();
      r.reply = reply.value_or("no reply within " + std::to_string(o.timeout) + " s");
      status.finish();
      printReply(text + " (from the scope)", r.reply);
      return r;
    };
    if (code == exit_code::ok)
      logger.stream(o.seconds > 0 ? std::optional<double>(o.seconds) : std::nullopt, [&](double t) {
        status.update(t, logger.counters());
        if (feed) feed->serveCommands(fromPage);
      });
  } catch (const log::NoReply& e) {
    std::cerr << "obsctl log: " << o.port << ": " << e.what() << "\n";
    code = exit_code::internal;
  } catch (const serial::SerialError& e) {
    status.finish();
    code = reportPortError("log", e);
  }
  status.finish();
  if (feed) feed->close();  // the pages are told the session ended; the server stops at return
  if (serial::StopSignals::requested())
    std::cerr << "obsctl log: " << signalName(serial::StopSignals::received()) << ": stopping\n";

  // What arrived is kept even when the run failed: it is what shows why.
  // A command refused for its argument was bad input: nothing is written for it.
  if (!o.csvPath.empty() && pinged && code != exit_code::badInput) trajectory::writeCsv(o.csvPath, logger.trajectory());
  const link::LinkCounters c = logger.counters();
  std::cout << formatLogSummary(c, logger.elapsed()) << std::endl;
  const auto fail = [&](const char* what, const std::string& why) {
    if (tolerated.count(what)) return;
    std::cerr << "obsctl log: " << why << " (--tolerate " << what << " to accept)\n";
    if (code == exit_code::ok) code = exit_code::internal;
  };
  if (c.corrupt > 0) fail("corrupt", std::to_string(c.corrupt) + " corrupt frame(s)");
  if (c.overruns > 0) fail("overrun", std::to_string(c.overruns) + " overrun(s)");
  if (c.seqGaps > 0) fail("gap", std::to_string(c.seqGaps) + " frame(s) missing from the sequence");
  return code;
}

}  // namespace obsctl::cli
