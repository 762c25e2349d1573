# The AVR firmware is built by Makefile.avr (avr-gcc, not this toolchain); this target
# runs it with the obsctl just built, so `cmake --build` makes the ELF too. Tests find
# the ELF through OBSCTL_FIRMWARE_ELF (firmware/README.md).
find_program(OBSCTL_AVR_GCC avr-gcc REQUIRED)
find_program(OBSCTL_MAKE NAMES make gmake REQUIRED)
set(OBSCTL_FIRMWARE_DIR ${PROJECT_BINARY_DIR}/firmware)
set(OBSCTL_FIRMWARE_ELF ${OBSCTL_FIRMWARE_DIR}/obsctl_fw.elf CACHE INTERNAL "The firmware ELF built by Makefile.avr")
set(OBSCTL_FIRMWARE_SPEC ${PROJECT_SOURCE_DIR}/specs/flexible_joint.toml CACHE FILEPATH "Spec the firmware is built from")
set(OBSCTL_FIRMWARE_BOARD duemilanove CACHE STRING "Board header (boards/BOARD.h) of the firmware")

# Always run: make itself knows whether anything changed (sources, header, obsctl).
add_custom_target(obsctl_firmware ALL
  COMMAND ${OBSCTL_MAKE} --no-print-directory -f ${PROJECT_SOURCE_DIR}/Makefile.avr
          OBSCTL=$<TARGET_FILE:obsctl> BUILD_DIR=${OBSCTL_FIRMWARE_DIR}
          SPEC=${OBSCTL_FIRMWARE_SPEC} BOARD=${OBSCTL_FIRMWARE_BOARD}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  BYPRODUCTS ${OBSCTL_FIRMWARE_ELF} ${OBSCTL_FIRMWARE_DIR}/obsctl_fw.hex
  DEPENDS obsctl
  COMMENT "Makefile.avr: firmware ELF and HEX for ${OBSCTL_FIRMWARE_BOARD}"
  VERBATIM)

# The hardware-in-the-loop variant (firmware/hil, make -f Makefile.avr HIL=1): its own
# ELF beside the normal one. After obsctl_firmware, so the two makes never share a
# half-written object.
set(OBSCTL_FIRMWARE_HIL_ELF ${OBSCTL_FIRMWARE_DIR}/obsctl_fw_hil.elf CACHE INTERNAL "The HIL firmware ELF built by Makefile.avr HIL=1")
add_custom_target(obsctl_firmware_hil ALL
  COMMAND ${OBSCTL_MAKE} --no-print-directory -f ${PROJECT_SOURCE_DIR}/Makefile.avr HIL=1
          OBSCTL=$<TARGET_FILE:obsctl> BUILD_DIR=${OBSCTL_FIRMWARE_DIR}
          SPEC=${OBSCTL_FIRMWARE_SPEC} BOARD=${OBSCTL_FIRMWARE_BOARD}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  BYPRODUCTS ${OBSCTL_FIRMWARE_HIL_ELF} ${OBSCTL_FIRMWARE_DIR}/obsctl_fw_hil.hex
  DEPENDS obsctl obsctl_firmware
  COMMENT "Makefile.avr HIL=1: hardware-in-the-loop firmware for ${OBSCTL_FIRMWARE_BOARD}"
  VERBATIM)
