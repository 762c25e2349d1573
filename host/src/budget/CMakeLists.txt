# The step's cycle budget against the loop rate, for the firmware build (obsctl step-budget).
obsctl_module(obsctl_budget SOURCES step_budget.cpp DEPS obsctl_spec)
