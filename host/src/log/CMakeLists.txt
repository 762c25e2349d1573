# obsctl log: a board's frames over a serial port into the trajectory CSV, with commands,
# a live status line and a clean end on Ctrl-C.
obsctl_module(obsctl_log
  SOURCES frame_link.cpp link_counters.cpp status_line.cpp logger.cpp
  DEPS obsctl_serial obsctl_run obsctl_trajectory)
