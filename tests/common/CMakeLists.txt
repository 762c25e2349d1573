obsctl_test(common_protocol_test
  SOURCES crc16_test.cpp cobs_test.cpp protocol_test.cpp sample_value_test.cpp
  DEPS obsctl_test_encoders obsctl_common_protocol)

# The same sources built by avr-gcc and run under simavr must produce the same
# bytes as the host build. The AVR toolchain and simavr are required (scripts/install-deps.sh
# installs them): a missing one must fail the build, not skip the check.
find_program(OBSCTL_AVR_GCC avr-gcc REQUIRED)
find_program(OBSCTL_SIMAVR simavr REQUIRED)
add_test(NAME common_protocol_avr_xcheck
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/avr_check.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/avr_xcheck ${CMAKE_C_COMPILER})
set_tests_properties(common_protocol_avr_xcheck PROPERTIES TIMEOUT 120)

# The loop step in float and double against a hand-written Euler step; the table sin
# against libm. The double test defines OBSCTL_REAL_DOUBLE itself (it is also set by
# nobody else: obsctl_loop_double keeps it private).
obsctl_test(common_loop_test
  SOURCES loop_float_test.cpp loop_double_test.cpp sin_table_test.cpp
  DEPS obsctl_loop_float obsctl_loop_double)
target_include_directories(common_loop_test PRIVATE ${PROJECT_SOURCE_DIR}/common/loop)

# The fixed-point primitives: AVR inline assembly under simavr against the portable C the
# host reference runs, on edge and random operands.
add_test(NAME common_fixed_avr_xcheck
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/avr_fixed_check.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/avr_fixed_xcheck ${CMAKE_C_COMPILER})
set_tests_properties(common_fixed_avr_xcheck PROPERTIES TIMEOUT 120)

# The fixed-point sine table and its error bound; saturation.
obsctl_test(common_fixed_test SOURCES fixed_test.cpp DEPS obsctl_common_fixed)

# The whole fixed-point step, chip (simavr) against host, bit for bit, on a header that
# obsctl synth generates for the robot at 5 kHz with firmware.arithmetic = "fixed".
add_test(NAME common_fixed_step_avr_xcheck
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/avr_fixed_step_check.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/avr_fixed_step_xcheck $<TARGET_FILE:obsctl> ${CMAKE_C_COMPILER})
set_tests_properties(common_fixed_step_avr_xcheck PROPERTIES TIMEOUT 300)
