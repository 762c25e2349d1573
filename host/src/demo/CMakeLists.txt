# The main job's firmware stage: per scenario, the firmware under simavr against the host
# reference, the plots (gnuplot in a child process) and the summary table.
obsctl_module(obsctl_demo
  SOURCES scenario_run.cpp gnuplot.cpp plots.cpp summary_table.cpp firmware_stage.cpp
  DEPS obsctl_run obsctl_firmware_build obsctl_reference obsctl_io obsctl_trajectory obsctl_util obsctl_spec)
