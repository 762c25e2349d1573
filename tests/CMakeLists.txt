include(GoogleTest)

# One GoogleTest executable per module keeps a failing build of one module from
# hiding the results of the others.
function(obsctl_test name)
  cmake_parse_arguments(T "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_DEPS} GTest::gtest_main obsctl_warnings)
  target_compile_definitions(${name} PRIVATE
    OBSCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OBSCTL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB OBSCTL_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/host/* ${CMAKE_CURRENT_SOURCE_DIR}/common
  ${CMAKE_CURRENT_SOURCE_DIR}/firmware)
foreach(dir ${OBSCTL_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
