# module sweep: one spec parameter swept over values, every method run and proven at each.
obsctl_module(obsctl_sweep
  SOURCES outcome.cpp analytic_limits.cpp sector_model.cpp sector_lmis.cpp sector_certificate.cpp baseline.cpp
          dmvt.cpp sweep.cpp format.cpp progress.cpp point_wire.cpp
  DEPS obsctl_pipeline obsctl_synth obsctl_verify obsctl_lmi obsctl_polytope obsctl_spec obsctl_solver)
