# The link module on its own: the frame decoder against good, damaged and mis-sized frames,
# linked without the simulator.
obsctl_test(link_test SOURCES frame_decoder_test.cpp DEPS obsctl_link)
