# obsctl log: the decoder against generated damage, the logger against a fake board, and
# the CLI end to end against obsctl simavr --pty running the real firmware.
obsctl_test(log_test SOURCES frame_stream_test.cpp status_line_test.cpp logger_test.cpp DEPS obsctl_log)

if(NOT DEFINED OBSCTL_FIRMWARE_ELF)
  set(OBSCTL_FIRMWARE_ELF ${PROJECT_BINARY_DIR}/firmware/obsctl_fw.elf)
endif()
obsctl_test(log_cli_test SOURCES log_cli_test.cpp DEPS obsctl_log)
target_compile_definitions(log_cli_test PRIVATE
  OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}"
  OBSCTL_EXE="$<TARGET_FILE:obsctl>")
add_dependencies(log_cli_test obsctl)
function(obsctl_log_cli_test_depend)
  if(TARGET obsctl_firmware)
    add_dependencies(log_cli_test obsctl_firmware)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL obsctl_log_cli_test_depend)
