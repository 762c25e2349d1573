# obsctl simavr / compare: the library pieces on synthetic data, then the CLI end to end on
# the real firmware ELF.
obsctl_test(run_test
  SOURCES trajectory_csv_test.cpp rc_filter_test.cpp vcd_writer_test.cpp compare_test.cpp pins_csv_test.cpp
  DEPS obsctl_run)

obsctl_test(run_cli_test SOURCES run_cli_test.cpp DEPS obsctl_trajectory)
obsctl_test_on_firmware(run_cli_test)
