# trajectory CSV: the row layout shared by obsctl simavr, simulate, log and compare.
obsctl_module(obsctl_trajectory SOURCES trajectory.cpp DEPS obsctl_util obsctl_spec)
