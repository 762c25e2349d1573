obsctl_test(relax_test SOURCES relax_test.cpp DEPS obsctl_relax obsctl_pipeline obsctl_verify obsctl_spec obsctl_io)
