#include "cli/port_errors.hpp"

#include <iostream>

#include "cli/exit_codes.hpp"

namespace obsctl::cli {

int exitCodeFor(serial::ErrorKind kind) {
  switch (kind) {
    case serial::ErrorKind::NotFound:
    case serial::ErrorKind::NotATty:
    case serial::ErrorKind::BaudRefused:
      return exit_code::badInput;
    case serial::ErrorKind::Busy:
    case serial::ErrorKind::Permission:
    case serial::ErrorKind::Timeout:
    case serial::ErrorKind::Disconnected:
    case serial::ErrorKind::Io:
      return exit_code::internal;
  }
  return exit_code::internal;
}

int reportPortError(const char* command, const serial::SerialError& e) {
  std::cerr << "obsctl " << command << ": " << e.what() << "\n";
  return exitCodeFor(e.kind());
}

}  // namespace obsctl::cli
