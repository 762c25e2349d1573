obsctl_test(verify_exact_test
  SOURCES exact_test.cpp
  DEPS obsctl_verify_exact)
obsctl_test(certificate_test SOURCES certificate_test.cpp DEPS obsctl_verify obsctl_synth)
