obsctl_module(obsctl_pipeline SOURCES design_run.cpp gain_bounds.cpp design_text.cpp DEPS obsctl_synth obsctl_sampled obsctl_verify obsctl_relax)
