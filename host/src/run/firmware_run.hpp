// One run of a firmware ELF under simavr, unpaced: PING for the sample layout, the commands
// in order (each after the previous one's reply), then streaming to the end. Frames become
// trajectory rows, the PWM pins' edges become RC filter outputs and, if asked, a VCD.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "run/commands.hpp"
#include "io/firmware_file.hpp"
#include "run/rc_filter.hpp"
#include "run/summary.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::sim {
class Simulator;
}

namespace obsctl::run {

struct FirmwareRunOptions {
  std::string elf;
  double seconds = 10.0;          // simulated, from power-up
  std::vector<Command> commands;  // after the PING, in order
  std::optional<double> rateHz;   // else firmware.json's rate_hz
  std::optional<std::string> firmwarePath;  // else gen/firmware.json beside the ELF, if any
  std::vector<std::string> pins{"D6", "D5", "D11", "D3"};  // the firmware's PWM outputs
  bool tracePins = false;
  bool vcd = false;
  RcParams rc;
  double outputInterval = 1e-3;  // seconds between RC output points
  double replyTimeout = 0.1;     // simulated seconds to wait for each reply
  double chunkSeconds = 0.05;    // pin edges are folded in and dropped after each chunk
  // Asked between chunks: true ends the run early, keeping what it has (Ctrl-C).
  std::function<bool()> stopRequested;
  // Called once the firmware has answered the PING, before the commands: what a debugger
  // would set in its memory (obsctl campaign's run start, firmware/obsctl_start.h).
  std::function<void(sim::Simulator&)> afterPing;
};

struct CommandReply {
  std::string command;
  double t = 0.0;  // simulated seconds when the reply arrived (or the wait ended)
  std::optional<std::string> reply;  // nullopt: none within the timeout
  bool refused = false;              // the reply is a NAK
  std::uint8_t nakReason = 0;        // OBSCTL_PROTO_NAK_*, when refused
};

struct PinSeries {
  std::string pin;    // "D6"
  std::string label;  // the signal it carries ("x1"), or the pin when no firmware.json says
  std::optional<PwmChannel> channel;
  std::vector<RcPoint> points;
};

struct FirmwareRun {
  trajectory::Trajectory trajectory;
  std::vector<PinSeries> pins;
  std::string vcd;  // the document, when asked for
  std::vector<CommandReply> replies;
  RunSummary summary;
  std::optional<io::FirmwareFile> firmware;
  bool stopped = false;  // stopRequested ended the run before --seconds
};

class RunFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws InputError for a bad ELF, firmware.json or option, RunFailure when the firmware does not
// answer the PING. onReply sees each reply as it arrives (for printing).
FirmwareRun runFirmware(const FirmwareRunOptions& options,
                        const std::function<void(const CommandReply&)>& onReply = {});

}  // namespace obsctl::run
