# obsctl simavr and compare: firmware runs as trajectories, pin outputs through the RC filter,
# VCD, and trajectory comparison.
obsctl_module(obsctl_run
  SOURCES sample_formats.cpp sample_rows.cpp rc_filter.cpp vcd_writer.cpp commands.cpp summary.cpp
          pins_csv.cpp firmware_run.cpp compare.cpp pty_bridge.cpp
  DEPS obsctl_firmware_file obsctl_simavr obsctl_serial obsctl_trajectory obsctl_util obsctl_spec)
