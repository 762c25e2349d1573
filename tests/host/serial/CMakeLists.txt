# Serial ports against pseudo-terminals: raw mode, rates, exclusivity, every error path.
obsctl_test(serial_test SOURCES serial_port_test.cpp pseudo_terminal_test.cpp DEPS obsctl_serial)
