include(GoogleTest)

# A TIMEOUT is a hang guard sized for the plain build; the sanitized build runs the same
# work several times slower (ASan, UBSan, -O1), so its guards are OBSCTL_TEST_TIME_FACTOR
# times longer. Tests never assert wall-clock time.
set(OBSCTL_TEST_TIME_FACTOR 1)
if(OBSCTL_SANITIZE)
  set(OBSCTL_TEST_TIME_FACTOR 3)
endif()

# Every test has a hang guard, so that a test that can hang fails by its name instead of
# holding the suite until CI's own limit ends it unnamed. The longest GoogleTest case takes
# about 50 s in the sanitized build; a case that needs more sets its own TIMEOUT.
math(EXPR OBSCTL_GTEST_TIMEOUT "180 * ${OBSCTL_TEST_TIME_FACTOR}")

# One GoogleTest executable per module keeps a failing build of one module from
# hiding the results of the others.
function(obsctl_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main obsctl_warnings obsctl_program)
  target_compile_definitions(${name} PRIVATE
    OBSCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OBSCTL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${OBSCTL_GTEST_TIMEOUT})
endfunction()

# A suite that runs the obsctl executable on the real firmware: it gets the ELF's path
# (OBSCTL_FIRMWARE_ELF) and obsctl's (OBSCTL_EXE), and is built after both (the top-level
# CMakeLists.txt adds firmware/, which requires avr-gcc, before tests/).
function(obsctl_test_on_firmware name)
  target_compile_definitions(${name} PRIVATE OBSCTL_FIRMWARE_ELF="${OBSCTL_FIRMWARE_ELF}" OBSCTL_EXE="$<TARGET_FILE:obsctl>")
  add_dependencies(${name} obsctl obsctl_firmware)
endfunction()

# The whole-message encoders the tests build frames with (the firmware's own messages and
# the commands with a payload), from common/protocol's writers; C, for the AVR checks too.
add_library(obsctl_test_encoders STATIC ${CMAKE_CURRENT_SOURCE_DIR}/common/protocol/obsctl_test_encoders.c)
target_include_directories(obsctl_test_encoders PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common/protocol)
target_link_libraries(obsctl_test_encoders PUBLIC obsctl_common_protocol PRIVATE obsctl_warnings)

file(GLOB OBSCTL_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/host/* ${CMAKE_CURRENT_SOURCE_DIR}/common
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware)
foreach(dir ${OBSCTL_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Fuzz targets and the replay of their corpora (docs/fuzzing.md).
add_subdirectory(fuzz)
