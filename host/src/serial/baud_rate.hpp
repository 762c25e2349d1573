// The line rate of an open tty, through Linux's termios2 (TCGETS2/TCSETS2, BOTHER), which
// takes any integer rate, 1,000,000 and non-standard ones alike, where termios.h has only
// the B* constants. Kept out of serial_port.cpp: <asm/termbits.h> redefines struct termios
// and cannot share a translation unit with <termios.h>.
#pragma once

#include <cstdint>
#include <string>

namespace obsctl::serial {

// Asks for `baud` in both directions and returns the rate the driver reports back (drivers
// that cannot make a rate either fail the ioctl or report the rate they chose).
// Throws SerialError(Io) when the ioctl fails; `path` is for the message.
std::uint32_t setBaudRate(int fd, std::uint32_t baud, const std::string& path);
// The output rate the driver reports now.
std::uint32_t baudRate(int fd, const std::string& path);

// A UART receiver tolerates about 2 % of rate error (the same limit boards/obsctl_board_check.h
// puts on the AVR side), so a driver that rounds further than that has refused the rate.
bool baudCloseEnough(std::uint32_t requested, std::uint32_t reported);

}  // namespace obsctl::serial
