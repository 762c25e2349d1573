// How a front end that opens a serial port reports the port's failures: one line on stderr,
// and the exit code of its kind (docs/serial.md): a port that does not exist, is not a
// terminal or refuses the baud is bad input (2); a busy, unreadable or vanished port is a
// run failure (1).
#pragma once

#include "serial/serial_error.hpp"

namespace obsctl::cli {

int exitCodeFor(serial::ErrorKind kind);
// Prints "obsctl COMMAND: MESSAGE" and returns exitCodeFor(e.kind()).
int reportPortError(const char* command, const serial::SerialError& e);

}  // namespace obsctl::cli
