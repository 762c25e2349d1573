# obsctl demo end to end with the real firmware: every stage, the four scenario folders and
# the summary table. The ELF is OBSCTL_FIRMWARE_ELF, as in tests/firmware.
obsctl_test(demo_test SOURCES demo_test.cpp DEPS obsctl_spec)
obsctl_test_on_firmware(demo_test)
