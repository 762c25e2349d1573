obsctl_test(codegen_test SOURCES header_test.cpp fixed_header_test.cpp DEPS obsctl_codegen)
