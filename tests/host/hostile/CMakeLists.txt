# The promise on bad input (docs/input-promise.md), checked on the obsctl executable with
# the corpus in corpus/ and inputs the test generates.
obsctl_test(hostile_input_test SOURCES hostile_input_test.cpp DEPS)
obsctl_test_on_firmware(hostile_input_test)
