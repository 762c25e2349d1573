# obsctl report: claims refused without their value (unit), the quotations file, and the
# generator end to end on a CI-sized horizon with the real firmware (OBSCTL_FIRMWARE_ELF).
if(NOT DEFINED OBSCTL_FIRMWARE_ELF)
  set(OBSCTL_FIRMWARE_ELF ${PROJECT_BINARY_DIR}/firmware/obsctl_fw.elf)
endif()
obsctl_test(report_test SOURCES claim_test.cpp paper_claims_test.cpp report_cli_test.cpp DEPS obsctl_report)
target_compile_definitions(report_test PRIVATE OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}")
add_dependencies(report_test obsctl)

function(obsctl_report_test_depend)
  if(TARGET obsctl_firmware)
    add_dependencies(report_test obsctl_firmware)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL obsctl_report_test_depend)
