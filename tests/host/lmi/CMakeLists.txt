obsctl_test(lmi_test SOURCES lmi_builder_test.cpp DEPS obsctl_lmi)
