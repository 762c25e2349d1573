# simavr harness tests (on fixture firmware built here) and tests of the real firmware.

# ---- fixture firmware, built with avr-gcc ----
find_program(OBSCTL_AVR_GCC avr-gcc REQUIRED)
set(OBSCTL_SIM_FIXTURE_DIR ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
set(OBSCTL_SIM_FIXTURES)
pkg_check_modules(SIMAVR_AVR QUIET simavr-avr)
set(fixture_src ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/harness_fixture.c)
file(GLOB fixture_proto ${PROJECT_SOURCE_DIR}/common/protocol/*.c ${PROJECT_SOURCE_DIR}/common/protocol/*.h)
set(fixture_flags -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=c11 -Wall -Wextra -Werror
    -I${PROJECT_SOURCE_DIR}/common ${SIMAVR_AVR_CFLAGS})
# name;extra define;keeps the .mmcu section
foreach(variant "harness_fixture;;1" "fixture_done;-DFIXTURE_DONE;1" "fixture_crash;-DFIXTURE_CRASH;1" "fixture_wild_index;-DFIXTURE_WILD_INDEX;1"
                "fixture_no_mmcu;-DFIXTURE_NO_MMCU;0")
  list(GET variant 0 name)
  list(GET variant 1 define)
  list(GET variant 2 mmcu)
  set(elf ${OBSCTL_SIM_FIXTURE_DIR}/${name}.elf)
  set(ldflags)
  if(mmcu)
    set(ldflags ${SIMAVR_AVR_LDFLAGS})
  endif()
  add_custom_command(OUTPUT ${elf}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${OBSCTL_SIM_FIXTURE_DIR}
    COMMAND ${OBSCTL_AVR_GCC} ${fixture_flags} ${define} -o ${elf} ${fixture_src}
            ${PROJECT_SOURCE_DIR}/common/protocol/obsctl_cobs.c
            ${PROJECT_SOURCE_DIR}/common/protocol/obsctl_crc16.c
            ${PROJECT_SOURCE_DIR}/common/protocol/obsctl_protocol.c ${ldflags}
    DEPENDS ${fixture_src} ${fixture_proto}
    COMMENT "avr-gcc: simavr fixture ${name}.elf"
    VERBATIM)
  list(APPEND OBSCTL_SIM_FIXTURES ${elf})
endforeach()
# A stand-in firmware speaking the whole protocol, to check firmware_test itself.
set(proto_src ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/protocol_fixture.c)
set(proto_elf ${OBSCTL_SIM_FIXTURE_DIR}/protocol_fixture.elf)
add_custom_command(OUTPUT ${proto_elf}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${OBSCTL_SIM_FIXTURE_DIR}
  COMMAND ${OBSCTL_AVR_GCC} ${fixture_flags} -I${CMAKE_CURRENT_SOURCE_DIR}/fixtures -o ${proto_elf} ${proto_src}
          ${PROJECT_SOURCE_DIR}/common/protocol/obsctl_cobs.c
          ${PROJECT_SOURCE_DIR}/common/protocol/obsctl_crc16.c
          ${PROJECT_SOURCE_DIR}/common/protocol/obsctl_protocol.c ${SIMAVR_AVR_LDFLAGS}
  DEPENDS ${proto_src} ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/protocol_fixture_gains.h ${PROJECT_SOURCE_DIR}/common/obsctl_vocabulary.h
          ${fixture_proto}
  COMMENT "avr-gcc: simavr fixture protocol_fixture.elf"
  VERBATIM)
list(APPEND OBSCTL_SIM_FIXTURES ${proto_elf})
add_custom_target(obsctl_sim_fixtures DEPENDS ${OBSCTL_SIM_FIXTURES})

obsctl_test(simavr_harness_test
  SOURCES pin_trace_test.cpp harness_test.cpp
  DEPS obsctl_simavr)
target_compile_definitions(simavr_harness_test PRIVATE OBSCTL_SIM_FIXTURE_DIR="${OBSCTL_SIM_FIXTURE_DIR}")
add_dependencies(simavr_harness_test obsctl_sim_fixtures)

# ---- the real firmware ----
# Built by firmware/CMakeLists.txt (Makefile.avr) as OBSCTL_FIRMWARE_ELF, its generated
# header in gen/ next to it.
obsctl_test(firmware_test SOURCES firmware_test.cpp DEPS obsctl_simavr obsctl_firmware_file obsctl_link_samples obsctl_run)
target_compile_definitions(firmware_test PRIVATE OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}")

# The same tests on the stand-in firmware, so that they are known to pass on a correct
# implementation of the protocol.
add_dependencies(firmware_test obsctl_sim_fixtures)
add_test(NAME firmware_test_on_protocol_fixture COMMAND firmware_test)
set_tests_properties(firmware_test_on_protocol_fixture PROPERTIES
  ENVIRONMENT "OBSCTL_FIRMWARE_ELF=${OBSCTL_SIM_FIXTURE_DIR}/protocol_fixture.elf;OBSCTL_FIRMWARE_JSON=${CMAKE_CURRENT_SOURCE_DIR}/fixtures/protocol_fixture.json"
  TIMEOUT 300)

# The same suite on the 5 kHz firmware (obsctl_firmware_fast).
add_test(NAME firmware_test_at_5khz COMMAND firmware_test)
set_tests_properties(firmware_test_at_5khz PROPERTIES
  ENVIRONMENT "OBSCTL_FIRMWARE_ELF=${OBSCTL_FIRMWARE_FAST_ELF}"
  TIMEOUT 300)

# The firmware against the host reference (obsctl simulate's loop) from the same spec and
# the gains its build synthesised (gen/gains.json next to the ELF).
obsctl_test(firmware_reference_test SOURCES firmware_reference_test.cpp
  DEPS obsctl_simavr obsctl_firmware_build obsctl_reference obsctl_io obsctl_firmware_file obsctl_run)
target_compile_definitions(firmware_reference_test PRIVATE
  OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}"
  OBSCTL_FIRMWARE_SPEC="${OBSCTL_FIRMWARE_SPEC}")
# The 5 kHz measurement: the same tests on the 5 kHz firmware, 10 s of every scenario with
# the SAMPLE stream on (decimation OBSCTL_FIRMWARE_FAST_DECIMATION).
add_test(NAME firmware_reference_test_at_5khz COMMAND firmware_reference_test)
set_tests_properties(firmware_reference_test_at_5khz PROPERTIES
  ENVIRONMENT "OBSCTL_FIRMWARE_ELF=${OBSCTL_FIRMWARE_FAST_ELF};OBSCTL_FIRMWARE_SPEC=${OBSCTL_FIRMWARE_FAST_SPEC}"
  TIMEOUT 900)

# The firmware whose emulated plant is not the design model ([plant.true],
# obsctl_firmware_true_plant) against the host reference of the same spec.
add_test(NAME firmware_reference_test_true_plant COMMAND firmware_reference_test
  --gtest_filter=*HostBuildOfTheSameStepIsBitIdentical*:*HostDoubleIsWithinToleranceOfEachPeak*:*StreamIsComplete*)
set_tests_properties(firmware_reference_test_true_plant PROPERTIES
  ENVIRONMENT "OBSCTL_FIRMWARE_ELF=${OBSCTL_FIRMWARE_TRUE_ELF};OBSCTL_FIRMWARE_SPEC=${OBSCTL_FIRMWARE_TRUE_SPEC}"
  TIMEOUT 900)

# A rate the chip cannot sustain is refused by Makefile.avr with the measured budget.
add_test(NAME firmware_rate_refused_at_build_time
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/rate_refused.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:obsctl>
          ${CMAKE_CURRENT_BINARY_DIR}/rate_refused)
set_tests_properties(firmware_rate_refused_at_build_time PROPERTIES TIMEOUT 300)

# A rate outside the gains' certified range is refused by Makefile.avr, the range named.
add_test(NAME firmware_uncertified_rate_refused
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/uncertified_rate_refused.sh ${PROJECT_SOURCE_DIR} $<TARGET_FILE:obsctl>
          ${CMAKE_CURRENT_BINARY_DIR}/uncertified_rate_refused)
set_tests_properties(firmware_uncertified_rate_refused PROPERTIES TIMEOUT 300)

foreach(firmware obsctl_firmware obsctl_firmware_fast obsctl_firmware_true_plant)
  add_dependencies(firmware_test ${firmware})
  add_dependencies(firmware_reference_test ${firmware})
endforeach()

# Hardware in the loop end to end: obsctl hil against firmware/hil (obsctl_firmware_hil),
# in simavr in process and through obsctl simavr --pty, against obsctl simulate --hil.
obsctl_test(hil_firmware_test SOURCES hil_firmware_test.cpp DEPS obsctl_trajectory)
target_compile_definitions(hil_firmware_test PRIVATE
  OBSCTL_FIRMWARE_HIL_ELF="${OBSCTL_FIRMWARE_HIL_ELF}"
  OBSCTL_FIRMWARE_HIL_SPEC="${OBSCTL_FIRMWARE_HIL_SPEC}"
  OBSCTL_FIRMWARE_HIL_RATE=${OBSCTL_FIRMWARE_HIL_RATE}
  OBSCTL_EXE="$<TARGET_FILE:obsctl>")
add_dependencies(hil_firmware_test obsctl obsctl_firmware_hil)
