// A logging session on a serial port: PING to learn the sample layout, commands with their
// replies, then frames into trajectory rows until told to stop. The same steps as
// run/firmware_run on the simulator, in wall-clock time over a real byte stream: nothing
// here knows whether a board or `obsctl simavr --pty` is on the other end.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "link/frame_link.hpp"
#include "link/link_counters.hpp"
#include "log/sample_sink.hpp"
#include "link/commands.hpp"
#include "link/sample_rows.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::log {

// The board did not answer in time: no PING reply (not an obsctl firmware, wrong baud, a
// bootloader still running) or no reply to a command.
class NoReply : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LoggerOptions {
  double rateHz = 1000.0;    // turns the sample's step into t
  link::SampleFormats formats;  // of the board's build; its PING reply must match them
  double replyTimeout = 2.0; // seconds to wait for each reply
  double pingRetry = 0.25;   // seconds between PINGs until one is answered
};

class Logger {
 public:
  using Clock = std::chrono::steady_clock;
  // `stop` is polled between reads (at least every 50 ms): a signal flag, say.
  Logger(serial::SerialPort& port, const LoggerOptions& options, std::function<bool()> stop = {});

  // PINGs (repeatedly, every pingRetry) until a reply; then samples can become rows.
  // Returns the reply's description. Throws NoReply.
  std::string ping();
  // Sends one command and waits for its reply, streaming meanwhile. nullopt on timeout.
  std::optional<std::string> exchange(const link::Command& command);
  // Whether the last exchange's reply was a NAK, and its OBSCTL_PROTO_NAK_* reason.
  bool lastRefused() const { return lastRefused_; }
  std::uint8_t lastNakReason() const { return lastNakReason_; }
  // Streams until `seconds` have passed (none: until stop), or stop. Calls onTick about
  // every 50 ms with the seconds since this logger began. Returns true if it was stopped.
  bool stream(std::optional<double> seconds, const std::function<void(double)>& onTick = {});

  double elapsed() const;
  link::LinkCounters counters() const { return tracker_.current(link_.stats()); }
  // The rows so far (empty before the PING reply).
  const trajectory::Trajectory& trajectory() const;
  std::optional<obsctl_proto_dims_t> dims() const { return dims_; }
  // Also hands every row and, in stream(), the counters to `sink` (not owned; nullptr: none).
  // Set before ping().
  void setSink(SampleSink* sink) { sink_ = sink; }

 private:
  void onFrame(const link::Frame& f);
  void addRow(const link::Frame& f);
  bool stopRequested() const { return stop_ && stop_(); }
  // Receives until `done` or the deadline; false on timeout or stop.
  bool receiveUntil(const std::function<bool()>& done, Clock::time_point deadline);

  link::FrameLink link_;
  LoggerOptions options_;
  std::function<bool()> stop_;
  Clock::time_point start_;
  link::LinkCountersTracker tracker_;
  std::optional<obsctl_proto_dims_t> dims_;
  std::optional<link::SampleRows> rows_;
  std::vector<link::Frame> early_;    // samples before the PING reply (a board already streaming)
  std::vector<link::Frame> replies_;  // not yet matched to a command
  trajectory::Trajectory empty_;
  bool lastRefused_ = false;
  std::uint8_t lastNakReason_ = 0;
  std::string portPath_;  // for messages
  SampleSink* sink_ = nullptr;
};

}  // namespace obsctl::log
