# obsctl simavr and compare: firmware runs as trajectories, pin outputs through the RC filter,
# VCD, and trajectory comparison.
obsctl_module(obsctl_run
  SOURCES gains_header.cpp sample_rows.cpp rc_filter.cpp vcd_writer.cpp commands.cpp summary.cpp
          pins_csv.cpp firmware_run.cpp compare.cpp
  DEPS obsctl_simavr obsctl_trajectory obsctl_util obsctl_spec)
