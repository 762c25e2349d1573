# The live scope and obsctl plot: the feed, the bind rule, the server over loopback and the
# offline page as units; then the page itself in Debian's headless chromium against
# obsctl simavr --pty (skipped, saying so, only where chromium is not installed).
obsctl_test(scope_test SOURCES scope_feed_test.cpp bind_policy_test.cpp scope_server_test.cpp offline_page_test.cpp
  DEPS obsctl_scope)
pkg_check_modules(HTTPLIB_TEST REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(scope_test PRIVATE PkgConfig::HTTPLIB_TEST nlohmann_json::nlohmann_json)

# python3 drives both (scripts/install-deps.sh installs it).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
get_filename_component(fw_dir ${OBSCTL_FIRMWARE_ELF} DIRECTORY)
add_test(NAME scope_browser
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scope_browser_test.py $<TARGET_FILE:obsctl>
          ${OBSCTL_FIRMWARE_ELF} ${fw_dir}/gen/firmware.json ${CMAKE_CURRENT_BINARY_DIR}/scope_browser)
# The script bounds itself (150 s) and ends every process it started; 77: no chromium.
set_tests_properties(scope_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)

# obsctl hil --scope: the stream read as a page reads it, against the HIL firmware on the pty.
get_filename_component(hil_dir ${OBSCTL_FIRMWARE_HIL_ELF} DIRECTORY)
add_test(NAME scope_hil
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scope_hil_test.py $<TARGET_FILE:obsctl>
          ${OBSCTL_FIRMWARE_HIL_ELF} ${OBSCTL_FIRMWARE_HIL_SPEC} ${hil_dir}/gen/gains.json
          ${CMAKE_CURRENT_BINARY_DIR}/scope_hil)
set_tests_properties(scope_hil PROPERTIES TIMEOUT 180)

# The commands' error paths, through the obsctl executable.
obsctl_test(scope_cli_test SOURCES scope_cli_test.cpp DEPS obsctl_io obsctl_util)
add_dependencies(scope_cli_test obsctl)
