#include "serial/stop_signals.hpp"

namespace obsctl::serial {

namespace {

volatile std::sig_atomic_t gReceived = 0;

extern "C" void onStopSignal(int sig) { gReceived = sig; }

}  // namespace

StopSignals::StopSignals() {
  gReceived = 0;
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  // No SA_RESTART: the wait in progress must return EINTR. SA_RESETHAND: one-shot.
  sa.sa_flags = SA_RESETHAND;
  ::sigaction(SIGINT, &sa, &previousInt_);
  ::sigaction(SIGTERM, &sa, &previousTerm_);
}

StopSignals::~StopSignals() {
  ::sigaction(SIGINT, &previousInt_, nullptr);
  ::sigaction(SIGTERM, &previousTerm_, nullptr);
}

int StopSignals::received() { return gReceived; }

}  // namespace obsctl::serial
