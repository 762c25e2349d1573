# The AVR firmware is built by Makefile.avr (avr-gcc, not this toolchain); this target
# runs it with the obsctl just built, so `cmake --build` makes the ELF too. Tests find
# the ELF through OBSCTL_FIRMWARE_ELF (firmware/README.md).
find_program(OBSCTL_AVR_GCC avr-gcc REQUIRED)
find_program(OBSCTL_MAKE NAMES make gmake REQUIRED)
set(OBSCTL_FIRMWARE_DIR ${PROJECT_BINARY_DIR}/firmware)
set(OBSCTL_FIRMWARE_ELF ${OBSCTL_FIRMWARE_DIR}/obsctl_fw.elf CACHE INTERNAL "The firmware ELF built by Makefile.avr")
set(OBSCTL_FIRMWARE_SPEC ${PROJECT_SOURCE_DIR}/specs/flexible_joint.toml CACHE FILEPATH "Spec the firmware is built from")
set(OBSCTL_FIRMWARE_BOARD duemilanove CACHE STRING "Board header (boards/BOARD.h) of the firmware")

# One firmware build by Makefile.avr into its own folder: target NAME, from SPEC, ELF
# named ELF_NAME, extra make arguments after MAKE_ARGS. Always run: make itself knows
# whether anything changed (sources, header, obsctl).
function(obsctl_firmware_build name dir spec elf_name comment)
  cmake_parse_arguments(ARG "" "" "MAKE_ARGS" ${ARGN})
  add_custom_target(${name} ALL
    COMMAND ${OBSCTL_MAKE} --no-print-directory -f ${PROJECT_SOURCE_DIR}/Makefile.avr ${ARG_MAKE_ARGS}
            OBSCTL=$<TARGET_FILE:obsctl> BUILD_DIR=${dir}
            SPEC=${spec} BOARD=${OBSCTL_FIRMWARE_BOARD}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    BYPRODUCTS ${dir}/${elf_name}.elf ${dir}/${elf_name}.hex
    DEPENDS obsctl
    COMMENT "${comment}"
    VERBATIM)
endfunction()

obsctl_firmware_build(obsctl_firmware ${OBSCTL_FIRMWARE_DIR} ${OBSCTL_FIRMWARE_SPEC} obsctl_fw
  "Makefile.avr: firmware ELF and HEX for ${OBSCTL_FIRMWARE_BOARD}")

# The firmware spec with keys changed, for the tests: obsctl synth --set (Makefile.avr's
# SET, in MAKE_ARGS) writes the edited spec beside the outputs (gen/spec.toml), which the
# tests load. Built into PROJECT_BINARY_DIR/SUBDIR; the tests find the spec and the ELF
# through OBSCTL_FIRMWARE_<VAR>_SPEC and OBSCTL_FIRMWARE_<VAR>_ELF.
function(obsctl_firmware_variant name var subdir elf_name what comment)
  set(dir ${PROJECT_BINARY_DIR}/${subdir})
  set(OBSCTL_FIRMWARE_${var}_SPEC ${dir}/gen/spec.toml CACHE INTERNAL "Spec of the ${what} firmware")
  set(OBSCTL_FIRMWARE_${var}_ELF ${dir}/${elf_name}.elf CACHE INTERNAL "The ${what} firmware ELF")
  obsctl_firmware_build(${name} ${dir} ${OBSCTL_FIRMWARE_SPEC} ${elf_name} "${comment}" ${ARGN})
endfunction()

# The hardware-in-the-loop variant (firmware/hil, make -f Makefile.avr HIL=1): the firmware
# spec at OBSCTL_FIRMWARE_HIL_RATE, because the HIL loop cannot hold the robot's 1 kHz at
# 1 Mbaud (docs/benchmarks.md measures what it can, bench/hil_rate.sh), and in float: the
# HIL halves (common/loop/obsctl_loop_halves.h, obsctl simulate --hil) are the float loop's.
set(OBSCTL_FIRMWARE_HIL_RATE 250 CACHE STRING "Loop rate (Hz) of the HIL firmware the tests build")
obsctl_firmware_variant(obsctl_firmware_hil HIL firmware-hil obsctl_fw_hil HIL
  "Makefile.avr HIL=1: hardware-in-the-loop firmware at ${OBSCTL_FIRMWARE_HIL_RATE} Hz for ${OBSCTL_FIRMWARE_BOARD}"
  MAKE_ARGS HIL=1 "SET=firmware.rate_hz=${OBSCTL_FIRMWARE_HIL_RATE} firmware.arithmetic=\"float\"")

# The firmware at 5 kHz and its SAMPLE decimation, for the tests; its build passes
# Makefile.avr's step-budget rule like any other.
set(OBSCTL_FIRMWARE_FAST_RATE 5000 CACHE STRING "Loop rate (Hz) of the fast firmware the tests build")
set(OBSCTL_FIRMWARE_FAST_DECIMATION 25 CACHE STRING "SAMPLE decimation of the fast firmware")
obsctl_firmware_variant(obsctl_firmware_fast FAST firmware-fast obsctl_fw fast
  "Makefile.avr: firmware at ${OBSCTL_FIRMWARE_FAST_RATE} Hz for ${OBSCTL_FIRMWARE_BOARD}"
  MAKE_ARGS "SET=firmware.rate_hz=${OBSCTL_FIRMWARE_FAST_RATE} firmware.decimation=${OBSCTL_FIRMWARE_FAST_DECIMATION}")

# The firmware with a plant that is not the design model, for the tests: a [plant.true]
# block (stiffness -30 %, gamma +30 %). The observer and the controller are the design's;
# the emulated plant is the block's.
obsctl_firmware_variant(obsctl_firmware_true_plant TRUE firmware-true-plant obsctl_fw true-plant
  "Makefile.avr: firmware with a [plant.true] plant for ${OBSCTL_FIRMWARE_BOARD}"
  MAKE_ARGS "SET=plant.true.parameters={gamma=\"1.3*gamma\"} plant.true.A=[[-10.0,1.0,0.0,0.0],[-34.02,-1.26,34.02,0.0],[0.0,0.0,-22.0,1.0],[1.95,0.0,-13.65,-6.0]]")

# The Uno's optiboot built from Debian's source so that it fits its boot section
# (Makefile.avr says why), for obsctl board --board uno in the tests.
set(OBSCTL_OPTIBOOT_HEX ${PROJECT_BINARY_DIR}/optiboot/optiboot_atmega328.hex CACHE INTERNAL "optiboot that fits the Uno")
add_custom_target(obsctl_optiboot ALL
  COMMAND ${OBSCTL_MAKE} --no-print-directory -f ${PROJECT_SOURCE_DIR}/Makefile.avr optiboot
          OBSCTL=$<TARGET_FILE:obsctl> BUILD_DIR=${PROJECT_BINARY_DIR}/optiboot BOARD=uno
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  BYPRODUCTS ${OBSCTL_OPTIBOOT_HEX}
  DEPENDS obsctl
  COMMENT "Makefile.avr optiboot: the Uno's bootloader from Debian's optiboot source"
  VERBATIM)
