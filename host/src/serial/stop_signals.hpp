// Ctrl-C and SIGTERM as a request to stop, for loops that must end cleanly (write their
// file, close their port) rather than die mid-write. While an object lives, SIGINT and
// SIGTERM only set a flag; a blocking wait in SerialPort/PseudoTerminal returns early
// (EINTR) so the loop sees it at once. A second signal gets the default action (the
// handler is one-shot), so a stuck program still dies on the second Ctrl-C.
#pragma once

#include <csignal>

namespace obsctl::serial {

class StopSignals {
 public:
  StopSignals();   // installs the handlers
  ~StopSignals();  // restores the previous ones
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal that asked to stop, or 0.
  static int received();
  static bool requested() { return received() != 0; }

 private:
  struct sigaction previousInt_ {};
  struct sigaction previousTerm_ {};
};

}  // namespace obsctl::serial
