# obsctl report: claims refused without their value (unit), the quotations file, and the
# generator end to end on a CI-sized horizon with the real firmware (OBSCTL_FIRMWARE_ELF).
obsctl_test(report_test SOURCES claim_test.cpp paper_claims_test.cpp report_cli_test.cpp DEPS obsctl_report)
obsctl_test_on_firmware(report_test)
