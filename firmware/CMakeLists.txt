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

# The hardware-in-the-loop variant (firmware/hil, make -f Makefile.avr HIL=1) for the
# tests: the firmware spec at OBSCTL_FIRMWARE_HIL_RATE, in its own folder (its own
# generated header, gains and ELF), because the HIL loop cannot hold the robot's 1 kHz
# at 1 Mbaud: docs/benchmarks.md measures what it can (bench/hil_rate.sh).
set(OBSCTL_FIRMWARE_HIL_RATE 250 CACHE STRING "Loop rate (Hz) of the HIL firmware the tests build")
set(OBSCTL_FIRMWARE_HIL_DIR ${PROJECT_BINARY_DIR}/firmware-hil)
set(OBSCTL_FIRMWARE_HIL_SPEC ${OBSCTL_FIRMWARE_HIL_DIR}/spec.toml CACHE INTERNAL "Spec of the HIL firmware")
set(OBSCTL_FIRMWARE_HIL_ELF ${OBSCTL_FIRMWARE_HIL_DIR}/obsctl_fw_hil.elf CACHE INTERNAL "The HIL firmware ELF")
file(READ ${OBSCTL_FIRMWARE_SPEC} hil_spec)
string(REGEX REPLACE "\nrate_hz = [0-9.]+" "\nrate_hz = ${OBSCTL_FIRMWARE_HIL_RATE}" hil_spec_rated "${hil_spec}")
# The HIL halves (common/loop/obsctl_loop_halves.h, obsctl simulate --hil) are the float
# loop's: the HIL chip runs the observer in float whatever the firmware spec's arithmetic.
string(REGEX REPLACE "\narithmetic = \"[a-z]+\"" "\narithmetic = \"float\"" hil_spec_rated "${hil_spec_rated}")
if(hil_spec_rated STREQUAL hil_spec AND NOT hil_spec MATCHES "\nrate_hz = ${OBSCTL_FIRMWARE_HIL_RATE}\n")
  message(FATAL_ERROR "${OBSCTL_FIRMWARE_SPEC}: no 'rate_hz = ' line for the HIL firmware's rate")
endif()
file(CONFIGURE OUTPUT ${OBSCTL_FIRMWARE_HIL_SPEC} CONTENT "${hil_spec_rated}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${OBSCTL_FIRMWARE_SPEC})
obsctl_firmware_build(obsctl_firmware_hil ${OBSCTL_FIRMWARE_HIL_DIR} ${OBSCTL_FIRMWARE_HIL_SPEC} obsctl_fw_hil
  "Makefile.avr HIL=1: hardware-in-the-loop firmware at ${OBSCTL_FIRMWARE_HIL_RATE} Hz for ${OBSCTL_FIRMWARE_BOARD}"
  MAKE_ARGS HIL=1)

# The firmware at 5 kHz, for the tests: the firmware spec at
# OBSCTL_FIRMWARE_FAST_RATE and OBSCTL_FIRMWARE_FAST_DECIMATION, in its own folder; its
# build passes Makefile.avr's step-budget rule like any other.
set(OBSCTL_FIRMWARE_FAST_RATE 5000 CACHE STRING "Loop rate (Hz) of the fast firmware the tests build")
set(OBSCTL_FIRMWARE_FAST_DECIMATION 25 CACHE STRING "SAMPLE decimation of the fast firmware")
set(OBSCTL_FIRMWARE_FAST_DIR ${PROJECT_BINARY_DIR}/firmware-fast)
set(OBSCTL_FIRMWARE_FAST_SPEC ${OBSCTL_FIRMWARE_FAST_DIR}/spec.toml CACHE INTERNAL "Spec of the fast firmware")
set(OBSCTL_FIRMWARE_FAST_ELF ${OBSCTL_FIRMWARE_FAST_DIR}/obsctl_fw.elf CACHE INTERNAL "The fast firmware ELF")
string(REGEX REPLACE "\nrate_hz = [0-9.]+" "\nrate_hz = ${OBSCTL_FIRMWARE_FAST_RATE}" fast_spec "${hil_spec}")
string(REGEX REPLACE "\ndecimation = [0-9]+" "\ndecimation = ${OBSCTL_FIRMWARE_FAST_DECIMATION}" fast_spec "${fast_spec}")
if(NOT fast_spec MATCHES "\nrate_hz = ${OBSCTL_FIRMWARE_FAST_RATE}\n" OR NOT fast_spec MATCHES "\ndecimation = ${OBSCTL_FIRMWARE_FAST_DECIMATION}\n")
  message(FATAL_ERROR "${OBSCTL_FIRMWARE_SPEC}: no 'rate_hz = ' or 'decimation = ' line for the fast firmware")
endif()
file(CONFIGURE OUTPUT ${OBSCTL_FIRMWARE_FAST_SPEC} CONTENT "${fast_spec}" @ONLY)
obsctl_firmware_build(obsctl_firmware_fast ${OBSCTL_FIRMWARE_FAST_DIR} ${OBSCTL_FIRMWARE_FAST_SPEC} obsctl_fw
  "Makefile.avr: firmware at ${OBSCTL_FIRMWARE_FAST_RATE} Hz for ${OBSCTL_FIRMWARE_BOARD}")

# The firmware with a plant that is not the design model, for the tests: the firmware spec
# with a [plant.true] block (stiffness -30 %, gamma +30 %) in its own folder. The observer
# and the controller are the design's; the emulated plant is the block's.
set(OBSCTL_FIRMWARE_TRUE_DIR ${PROJECT_BINARY_DIR}/firmware-true-plant)
set(OBSCTL_FIRMWARE_TRUE_SPEC ${OBSCTL_FIRMWARE_TRUE_DIR}/spec.toml CACHE INTERNAL "Spec of the true-plant firmware")
set(OBSCTL_FIRMWARE_TRUE_ELF ${OBSCTL_FIRMWARE_TRUE_DIR}/obsctl_fw.elf CACHE INTERNAL "The true-plant firmware ELF")
set(true_block "[plant.true]\nparameters = { gamma = \"1.3 * gamma\" }\nA = [[-10.0, 1.0, 0.0, 0.0], [-34.02, -1.26, 34.02, 0.0], [0.0, 0.0, -22.0, 1.0], [1.95, 0.0, -13.65, -6.0]]\n\n[design]")
string(REPLACE "\n[design]" "\n${true_block}" true_spec "${hil_spec}")
if(true_spec STREQUAL hil_spec)
  message(FATAL_ERROR "${OBSCTL_FIRMWARE_SPEC}: no [design] line to put the [plant.true] block before")
endif()
file(CONFIGURE OUTPUT ${OBSCTL_FIRMWARE_TRUE_SPEC} CONTENT "${true_spec}" @ONLY)
obsctl_firmware_build(obsctl_firmware_true_plant ${OBSCTL_FIRMWARE_TRUE_DIR} ${OBSCTL_FIRMWARE_TRUE_SPEC} obsctl_fw
  "Makefile.avr: firmware with a [plant.true] plant for ${OBSCTL_FIRMWARE_BOARD}")
