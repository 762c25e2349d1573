# Hardware in the loop, host side: the plant in double against firmware/hil over a link
# (simavr in-process, or a serial port), and its stand-in compiled on the host for
# `obsctl simulate --hil`.
obsctl_module(obsctl_hil
  SOURCES hil_loop.cpp local_chip.cpp link_chip.cpp simavr_link.cpp serial_link.cpp timing_csv.cpp simulate_hil.cpp
  DEPS obsctl_log obsctl_link_port obsctl_link obsctl_serial obsctl_firmware_build obsctl_reference obsctl_run obsctl_simavr obsctl_trajectory obsctl_util obsctl_common_protocol)
