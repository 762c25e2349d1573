# obsctl demo end to end with the real firmware: every stage, the four scenario folders and
# the summary table. The ELF is OBSCTL_FIRMWARE_ELF, as in tests/firmware.
if(NOT DEFINED OBSCTL_FIRMWARE_ELF)
  set(OBSCTL_FIRMWARE_ELF ${PROJECT_BINARY_DIR}/firmware/obsctl_fw.elf)
endif()
obsctl_test(demo_test SOURCES demo_test.cpp DEPS)
target_compile_definitions(demo_test PRIVATE OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}")
add_dependencies(demo_test obsctl)

# The firmware directory may be added after tests/: look for its target at the end.
function(obsctl_demo_test_depend)
  if(TARGET obsctl_firmware)
    add_dependencies(demo_test obsctl_firmware)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL obsctl_demo_test_depend)
