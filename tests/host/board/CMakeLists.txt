# The virtual board end to end with the real tools: Debian's bootloader in simavr, the real
# avrdude through make -f Makefile.avr flash, obsctl log and obsctl hil on its pty.
obsctl_test(board_test SOURCES intel_hex_test.cpp DEPS obsctl_board)

obsctl_test(virtual_board_test SOURCES virtual_board_test.cpp DEPS obsctl_board obsctl_trajectory)
obsctl_test_on_firmware(virtual_board_test)
target_compile_definitions(virtual_board_test PRIVATE
  OBSCTL_FIRMWARE_SPEC="${OBSCTL_FIRMWARE_SPEC}"
  OBSCTL_FIRMWARE_BOARD="${OBSCTL_FIRMWARE_BOARD}"
  OBSCTL_FIRMWARE_HIL_ELF="${OBSCTL_FIRMWARE_HIL_ELF}"
  OBSCTL_FIRMWARE_HIL_SPEC="${OBSCTL_FIRMWARE_HIL_SPEC}"
  OBSCTL_FIRMWARE_HIL_RATE=${OBSCTL_FIRMWARE_HIL_RATE}
  OBSCTL_OPTIBOOT_HEX="${OBSCTL_OPTIBOOT_HEX}")
add_dependencies(virtual_board_test obsctl_firmware_hil obsctl_optiboot)
