# obsctl log: the decoder against generated damage, the logger against a fake board, and
# the CLI end to end against obsctl simavr --pty running the real firmware.
obsctl_test(log_test SOURCES frame_stream_test.cpp status_line_test.cpp logger_test.cpp DEPS obsctl_log obsctl_test_encoders)

obsctl_test(log_cli_test SOURCES log_cli_test.cpp DEPS obsctl_log obsctl_firmware_file obsctl_test_encoders)
obsctl_test_on_firmware(log_cli_test)
