obsctl_test(budget_test SOURCES step_budget_test.cpp DEPS obsctl_budget)

# obsctl memory-budget on the firmware ELF and the Uno's optiboot (firmware/CMakeLists.txt).
obsctl_test(memory_budget_test SOURCES memory_budget_test.cpp DEPS obsctl_budget obsctl_board)
obsctl_test_on_firmware(memory_budget_test)
target_compile_definitions(memory_budget_test PRIVATE OBSCTL_OPTIBOOT_HEX="${OBSCTL_OPTIBOOT_HEX}")
add_dependencies(memory_budget_test obsctl_optiboot)
