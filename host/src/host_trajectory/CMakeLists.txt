# The loop of a spec and gains on the host as a trajectory (obsctl simulate): discrete in
# one precision, continuous, or in HIL timing.
obsctl_module(obsctl_host_trajectory SOURCES host_trajectory.cpp
  DEPS obsctl_hil obsctl_firmware_build obsctl_reference obsctl_trajectory obsctl_spec)
