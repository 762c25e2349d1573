obsctl_module(obsctl_polytope SOURCES polytope.cpp DEPS obsctl_spec)
