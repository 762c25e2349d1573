# Serial ports (termios, any baud incl. non-standard ones) and pseudo-terminals: the byte
# link between the host and a board, or simavr's bridge. No protocol knowledge here.
obsctl_module(obsctl_serial
  SOURCES unique_fd.cpp serial_error.cpp baud_rate.cpp poll_wait.cpp serial_port.cpp pseudo_terminal.cpp stop_signals.cpp)

