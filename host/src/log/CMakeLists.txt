# obsctl log: a board's frames over a serial port into the trajectory CSV, with commands,
# a live status line and a clean end on Ctrl-C.
obsctl_module(obsctl_log
  SOURCES status_line.cpp logger.cpp
  DEPS obsctl_link_port obsctl_link_samples obsctl_serial obsctl_trajectory)
