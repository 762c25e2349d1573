obsctl_test(synth_test SOURCES synth_test.cpp DEPS obsctl_synth obsctl_verify obsctl_pipeline)
