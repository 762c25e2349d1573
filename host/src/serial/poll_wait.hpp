// Waiting on one descriptor with microsecond resolution (ppoll), for the pacing loops that
// need finer steps than poll()'s milliseconds.
#pragma once

#include <chrono>

namespace obsctl::serial {

enum class WaitResult { Ready, TimedOut, Interrupted };

// Waits until `events` (POLLIN, POLLOUT) are possible on fd or `timeout` passes (0: just
// look). `revents` gets what poll reported. Throws SerialError(Io) naming `path` on failure.
WaitResult waitFor(int fd, short events, std::chrono::microseconds timeout, short& revents, const char* path);

}  // namespace obsctl::serial
