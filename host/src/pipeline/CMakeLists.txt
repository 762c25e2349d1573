obsctl_module(obsctl_pipeline SOURCES design_run.cpp DEPS obsctl_synth obsctl_verify)
