# The firmware build's budgets: the step's cycles against the loop rate (obsctl step-budget),
# an ELF's flash and static RAM against the board's limits (obsctl memory-budget, libelf).
find_library(OBSCTL_LIBELF elf REQUIRED)
obsctl_module(obsctl_budget SOURCES step_budget.cpp memory_budget.cpp DEPS obsctl_spec ${OBSCTL_LIBELF})
