obsctl_test(reference_test SOURCES reference_test.cpp fixed_reference_test.cpp double_loop_test.cpp DEPS obsctl_firmware_build obsctl_reference obsctl_io obsctl_loop_float)
target_compile_definitions(reference_test PRIVATE OBSCTL_GENERATED_DIR="${PROJECT_BINARY_DIR}/generated"
  OBSCTL_GENERATED_SPEC="${OBSCTL_GENERATED_SPEC}")
