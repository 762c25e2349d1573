# obsctl campaign: the module and command (campaign_test), and the campaign split by real
# engines: a one-node Slurm cluster started by the test itself (campaign_slurm) and GNU
# parallel (campaign_parallel); both skipped (exit 77) without their Debian packages.
obsctl_test(campaign_test SOURCES campaign_test.cpp DEPS obsctl_campaign obsctl_firmware_file)
add_dependencies(campaign_test obsctl)
foreach(engine slurm parallel)
  add_test(NAME campaign_${engine}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${engine}_test.sh $<TARGET_FILE:obsctl> ${PROJECT_SOURCE_DIR})
  math(EXPR timeout "300 * ${OBSCTL_TEST_TIME_FACTOR}")
  set_tests_properties(campaign_${engine} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT ${timeout})
endforeach()
# The simavr backend: the firmware's campaign build under simavr (simavr_test.sh).
add_test(NAME campaign_simavr
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simavr_test.sh $<TARGET_FILE:obsctl> ${PROJECT_SOURCE_DIR})
math(EXPR timeout "600 * ${OBSCTL_TEST_TIME_FACTOR}")
set_tests_properties(campaign_simavr PROPERTIES TIMEOUT ${timeout})
