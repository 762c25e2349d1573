obsctl_test(sampled_test SOURCES sampled_test.cpp DEPS obsctl_sampled obsctl_synth obsctl_spec)
