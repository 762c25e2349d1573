obsctl_test(polytope_test SOURCES polytope_test.cpp DEPS obsctl_polytope)
