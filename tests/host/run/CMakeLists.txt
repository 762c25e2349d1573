# obsctl simavr / compare: the library pieces on synthetic data, then the CLI end to end on
# the real firmware ELF.
obsctl_test(run_test
  SOURCES trajectory_csv_test.cpp rc_filter_test.cpp vcd_writer_test.cpp compare_test.cpp commands_test.cpp
  DEPS obsctl_run)

if(NOT DEFINED OBSCTL_FIRMWARE_ELF)
  set(OBSCTL_FIRMWARE_ELF ${PROJECT_BINARY_DIR}/firmware/obsctl_fw.elf)
endif()
obsctl_test(run_cli_test SOURCES run_cli_test.cpp DEPS obsctl_trajectory)
target_compile_definitions(run_cli_test PRIVATE
  OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}"
  OBSCTL_EXE="$<TARGET_FILE:obsctl>")
add_dependencies(run_cli_test obsctl)
# The firmware directory may be added after tests/: look for its target at the end.
function(obsctl_run_cli_test_depend)
  if(TARGET obsctl_firmware)
    add_dependencies(run_cli_test obsctl_firmware)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL obsctl_run_cli_test_depend)
