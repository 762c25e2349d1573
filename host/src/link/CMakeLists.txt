# The link to a board, whatever carries the bytes (simavr's UART, a serial port, a pty):
# protocol frames and their decoder, the commands a user types, the link's counters.
# Only common/protocol below it, so the logger does not link the simulator.
obsctl_module(obsctl_link SOURCES frame_decoder.cpp commands.cpp link_counters.cpp DEPS obsctl_common_protocol)
# Frames over a serial port (obsctl log, hil's serial link).
obsctl_module(obsctl_link_port SOURCES frame_link.cpp DEPS obsctl_link obsctl_serial)
# SAMPLE frames -> trajectory rows, with the formats firmware.json gives.
obsctl_module(obsctl_link_samples SOURCES sample_formats.cpp sample_rows.cpp
  DEPS obsctl_link obsctl_firmware_file obsctl_trajectory)
