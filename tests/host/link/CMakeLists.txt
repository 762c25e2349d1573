# The link module on its own, linked without the simulator: the frame decoder against good,
# damaged and mis-sized frames, the commands and replies, SAMPLE frames to rows.
obsctl_test(link_test SOURCES frame_decoder_test.cpp commands_test.cpp sample_rows_test.cpp
  DEPS obsctl_link obsctl_link_samples obsctl_test_encoders)
