obsctl_test(spec_test SOURCES spec_test.cpp spec_edits_test.cpp DEPS obsctl_spec)
