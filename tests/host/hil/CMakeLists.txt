# Host side of hardware in the loop: the loop's halves, the HIL timing loop, the timing CSV.
obsctl_test(hil_test SOURCES hil_test.cpp DEPS obsctl_hil obsctl_io)
target_compile_definitions(hil_test PRIVATE OBSCTL_GENERATED_DIR="${PROJECT_BINARY_DIR}/generated"
  OBSCTL_GENERATED_SPEC="${OBSCTL_GENERATED_SPEC}")
add_dependencies(hil_test obsctl_generated_header)
