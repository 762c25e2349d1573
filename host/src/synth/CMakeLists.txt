obsctl_module(obsctl_synth SOURCES cost_weight.cpp scaling.cpp synthesis.cpp
  DEPS obsctl_polytope obsctl_lmi obsctl_solver)
