obsctl_test(cli_test SOURCES cli_test.cpp DEPS)
add_dependencies(cli_test obsctl)
