// obsctl simavr --pty: the firmware's UART0 on a pseudo-terminal, in real time, so that any
// serial program (obsctl log, obsctl hil, a terminal) talks to the simulated board as it
// would to /dev/ttyUSB0.
//
// Built on our Simulator rather than simavr's uart_pty part: uart_pty runs its own thread
// against the core (our UART hooks and frame decoder would race with it), has no flow
// control towards the host, and leaves pacing to simavr's SLEEP handling. Here one thread
// does everything: the host's bytes go in through the Simulator's XON/XOFF-paced queue
// (none lost), the firmware's bytes go out to the pty at the end of each slice, and the
// loop sleeps whenever simulated time is ahead of wall time.
//
// The pty's master runs in packet mode, so the bridge sees the client's tcflush(TCIFLUSH)
// and drops its backlog then, as a board's stale bytes vanish when a port is opened.
//
// As a board (obsctl board, host/src/board): the chip starts from a flash image, the pty
// keeps no slave open so that a client's open is seen, and two things a real board does
// are added. Auto-reset: opening the port pulses DTR, which resets the chip through a
// capacitor, so every open resets the core (EXTRF set). Line rate: a pty carries bytes
// at any rate, so the bridge compares the rate the client set (its termios, read on the
// master) with the UART's (UBRR0, U2X0) and, past a UART's tolerance, drops the bytes a
// real UART would garble, both ways; bytes for a UART whose receiver is off (RXEN0 clear:
// the chip just reset) are dropped too.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace obsctl::sim {
class Simulator;
}
namespace obsctl::serial {
class PseudoTerminal;
}

namespace obsctl::run {

struct PtyBridgeOptions {
  std::string elf;
  std::optional<double> seconds;  // simulated (= wall) seconds from power-up; none: until stopped
  // Simulated time run between two looks at the pty: the bridge's added latency, both ways.
  double sliceSeconds = 100e-6;
  // Bytes read from the host and not yet taken by the firmware, beyond which the bridge
  // stops reading: the rest waits in the kernel's pty buffer, which blocks the writer.
  std::size_t maxPendingInput = 1024;
  // Firmware bytes kept for a client that is slow to read (a busy host), on top of what the
  // kernel's pty buffer holds; beyond it they are dropped, as a USB-serial driver's buffer
  // overflows. Discarded when the client flushes its input, as SerialPort does on open, so
  // a new client gets fresh bytes.
  std::size_t maxBacklog = 64 * 1024;
  // Board behaviours (above); off for obsctl simavr --pty.
  bool resetOnOpen = false;
  // Largest relative difference between the client's rate and the UART's at which bytes
  // still pass; 0: no comparison.
  double baudTolerance = 0.0;
  // Told of each reset and of each change between a matching and a mismatched rate.
  std::function<void(const std::string&)> onEvent;
};

struct PtyBridgeSummary {
  double simulatedSeconds = 0.0;
  double wallSeconds = 0.0;
  double maxLagSeconds = 0.0;      // worst time simulated time trailed wall time
  std::uint64_t bytesToHost = 0;   // written by the firmware
  std::uint64_t bytesFromHost = 0; // taken by the firmware
  // Firmware bytes the host never got: over the backlog because nothing read the pty, or
  // held back and then discarded by a client that flushed its input on open.
  std::uint64_t droppedToHost = 0;
  // Board: auto-resets, and bytes dropped for a mismatched rate (to the host, from it).
  std::uint64_t resets = 0;
  std::uint64_t garbledToHost = 0;
  std::uint64_t garbledFromHost = 0;
  std::uint64_t deafFromHost = 0;  // arrived while UART0's receiver was off (RXEN0 clear)
  std::uint64_t frames = 0;        // good frames the firmware sent
  std::uint64_t corrupt = 0;       // should stay 0: the simulated UART does not corrupt
  bool crashed = false;
  std::string stopReason;          // "seconds", "stopped", or simavr's reason
};

class PtyBridge {
 public:
  // Throws InputError for a bad ELF, serial::SerialError when no pty can be had.
  explicit PtyBridge(const PtyBridgeOptions& options);
  // A chip made by the caller (a board's flash image); options.elf is not used.
  PtyBridge(std::unique_ptr<sim::Simulator> chip, const PtyBridgeOptions& options);
  ~PtyBridge();
  PtyBridge(const PtyBridge&) = delete;
  PtyBridge& operator=(const PtyBridge&) = delete;

  // The client's end, e.g. /dev/pts/7.
  const std::string& path() const;

  // Runs until the options' seconds, a crash, or stopRequested() (checked every slice and
  // whenever a wait is interrupted by a signal).
  PtyBridgeSummary run(const std::function<bool()>& stopRequested);

  const sim::Simulator& chip() const { return *sim_; }

 private:
  void validate() const;
  void attach();
  void toHost(std::uint8_t byte);
  void flushToHost();
  void dropBacklog();
  void watchClient();
  void event(const std::string& what) const;

  PtyBridgeOptions options_;
  std::unique_ptr<serial::PseudoTerminal> pty_;
  std::unique_ptr<sim::Simulator> sim_;
  std::string out_;  // firmware bytes for the host, oldest first; [0, outStart_) already sent
  std::size_t outStart_ = 0;
  PtyBridgeSummary summary_;
  bool clientOpen_ = false;
  bool rateMatches_ = true;
  std::uint32_t clientBaud_ = 0;
  double uartBaud_ = 0.0;
};

// One line: "LABEL: S s simulated in W s wall (max lag L ms), F frames (C corrupt),
// B bytes to the host (D dropped), H from the host"; a board's adds
// ", R resets, G bytes dropped for a mismatched rate (T to the host, F from it), O from the
// host with UART0's receiver off".
// `label` starts the line ("board" for obsctl board).
std::string formatSummary(const PtyBridgeSummary& s, const std::string& label = "simavr --pty");

}  // namespace obsctl::run
