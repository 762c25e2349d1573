# Fuzz targets (docs/fuzzing.md). Each NAME has a target NAME_fuzz.cpp (the libFuzzer entry
# point), a seed corpus NAME/seeds/ and, once a crash has been found, NAME/regressions/.
# - Every build: fuzz_NAME_replay runs the seeds and the regressions once each through the
#   target (replay_main.cpp), as the CTest fuzz_NAME_replay.
# - OBSCTL_FUZZ (clang, with OBSCTL_SANITIZE): fuzz_NAME is the libFuzzer program, the
#   libraries it fuzzes carry coverage instrumentation, and the CTest fuzz_NAME runs it for
#   RUNS inputs from a fixed seed (run_fuzzer.sh): bounded and the same every time.
set(OBSCTL_FUZZ_WORK_DIR ${CMAKE_CURRENT_BINARY_DIR}/work)

function(obsctl_fuzz_target name)
  cmake_parse_arguments(F "" "RUNS;MAX_LEN" "SOURCES;DEPS;INSTRUMENT" ${ARGN})
  set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/${name}/seeds)
  set(inputs ${seeds})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/regressions)
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${name}/regressions)
  endif()
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzz.cpp ${F_SOURCES})

  add_executable(fuzz_${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp ${sources})
  target_include_directories(fuzz_${name}_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name}_replay PRIVATE ${F_DEPS} obsctl_warnings obsctl_program)
  add_test(NAME fuzz_${name}_replay COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(fuzz_${name}_replay PROPERTIES TIMEOUT 300)

  if(OBSCTL_FUZZ)
    add_executable(fuzz_${name} ${sources})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${F_DEPS} obsctl_warnings obsctl_program)
    foreach(lib ${F_INSTRUMENT})
      target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link)
    endforeach()
    add_test(NAME fuzz_${name}
      COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
              ${OBSCTL_FUZZ_WORK_DIR}/${name} ${F_RUNS} ${F_MAX_LEN} ${inputs})
    set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 900 LABELS fuzz)
  endif()
endfunction()

# ---- the firmware's command path built for the host (firmware_host/fw_host.h): the same
# sources as Makefile.avr's (the loop as the spec builds it, the board header, the
# generated obsctl_gains.h of the host build's spec), the UART replaced.
set(fw_board ${OBSCTL_FIRMWARE_BOARD})
# The board's clock as the preprocessor sees its header (which includes its chip's).
execute_process(COMMAND ${CMAKE_C_COMPILER} -E -dM -x c -I${PROJECT_SOURCE_DIR}/boards
                        ${PROJECT_SOURCE_DIR}/boards/${fw_board}.h
                OUTPUT_VARIABLE fw_board_macros COMMAND_ERROR_IS_FATAL ANY)
string(REGEX MATCH "#define OBSCTL_BOARD_F_CPU ([0-9]+UL)" fw_f_cpu "${fw_board_macros}")
set(fw_f_cpu ${CMAKE_MATCH_1})
file(GLOB fw_loop_sources ${PROJECT_SOURCE_DIR}/common/loop/*.c)
add_library(obsctl_fuzz_fw_host STATIC
  firmware_host/fw_host.c
  ${PROJECT_SOURCE_DIR}/firmware/obsctl_cmd.c
  ${PROJECT_SOURCE_DIR}/firmware/obsctl_app.c
  ${PROJECT_SOURCE_DIR}/firmware/obsctl_link.c
  ${fw_loop_sources})
add_dependencies(obsctl_fuzz_fw_host obsctl_generated_header)
target_include_directories(obsctl_fuzz_fw_host PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware_host ${PROJECT_SOURCE_DIR}/common ${PROJECT_SOURCE_DIR}/boards
  ${PROJECT_SOURCE_DIR}/firmware ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(obsctl_fuzz_fw_host PRIVATE
  OBSCTL_BOARD_HEADER="${fw_board}.h" F_CPU=${fw_f_cpu} OBSCTL_FW_RECORDS_VIA_VALUE)
target_compile_options(obsctl_fuzz_fw_host PRIVATE -ffp-contract=off)
target_link_libraries(obsctl_fuzz_fw_host PUBLIC obsctl_common_protocol m PRIVATE obsctl_warnings)

# RUNS are sized so that the seven runs take about 5 minutes of the sanitizer build's CI
# on two cores (docs/fuzzing.md has the measured times).
obsctl_fuzz_target(spec RUNS 6000 MAX_LEN 4096
  DEPS obsctl_spec INSTRUMENT obsctl_spec obsctl_symbolic)
obsctl_fuzz_target(expression RUNS 6000 MAX_LEN 256
  DEPS obsctl_symbolic INSTRUMENT obsctl_symbolic)
obsctl_fuzz_target(gains RUNS 20000 MAX_LEN 4096
  DEPS obsctl_io INSTRUMENT obsctl_io)
obsctl_fuzz_target(csv RUNS 20000 MAX_LEN 4096
  DEPS obsctl_trajectory INSTRUMENT obsctl_trajectory)
obsctl_fuzz_target(frame RUNS 50000 MAX_LEN 2048
  DEPS obsctl_simavr INSTRUMENT obsctl_simavr obsctl_common_protocol)
obsctl_fuzz_target(cobs RUNS 50000 MAX_LEN 2048
  DEPS obsctl_common_protocol INSTRUMENT obsctl_common_protocol)
obsctl_fuzz_target(firmware_cmd RUNS 50000 MAX_LEN 512
  DEPS obsctl_fuzz_fw_host obsctl_simavr INSTRUMENT obsctl_fuzz_fw_host)

# The harness itself: a crash found by a fuzz run fails its test (crash_fails_run.sh).
if(OBSCTL_FUZZ)
  add_executable(fuzz_canary ${CMAKE_CURRENT_SOURCE_DIR}/canary_fuzz.cpp)
  target_compile_options(fuzz_canary PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_canary PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_canary PRIVATE obsctl_warnings obsctl_program)
  add_test(NAME fuzz_crash_fails_the_run
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/crash_fails_run.sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh
            $<TARGET_FILE:fuzz_canary> ${OBSCTL_FUZZ_WORK_DIR}/canary ${CMAKE_CURRENT_SOURCE_DIR}/canary/seeds)
  set_tests_properties(fuzz_crash_fails_the_run PROPERTIES TIMEOUT 120 LABELS fuzz)
endif()
