# obsctl report: claims refused without their value (unit), the quotations file, and the
# generator end to end on a CI-sized horizon with the real firmware (OBSCTL_FIRMWARE_ELF).
obsctl_test(report_test SOURCES claim_test.cpp paper_claims_test.cpp report_cli_test.cpp DEPS obsctl_report)
obsctl_test_on_firmware(report_test)

# The committed report is what the generator writes today (its full horizon, 10 s a
# scenario and the whole Table I: about a minute).
add_test(NAME paper_reproduction_is_current
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/report_is_current.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} $<TARGET_FILE:obsctl>)
math(EXPR timeout "900 * ${OBSCTL_TEST_TIME_FACTOR}")
set_tests_properties(paper_reproduction_is_current PROPERTIES TIMEOUT ${timeout})
