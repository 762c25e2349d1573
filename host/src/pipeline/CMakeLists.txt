obsctl_module(obsctl_pipeline SOURCES design_run.cpp gain_bounds.cpp DEPS obsctl_synth obsctl_verify obsctl_relax)
