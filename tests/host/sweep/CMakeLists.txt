obsctl_test(sweep_test SOURCES analytic_limits_test.cpp sweep_test.cpp cli_sweep_test.cpp DEPS obsctl_sweep)
add_dependencies(sweep_test obsctl)
