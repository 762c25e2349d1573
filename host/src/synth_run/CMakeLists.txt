# obsctl synth's stages in order and its three files written together, below the command
# line, so that every caller runs the one sequence (synth_run/synth_run.hpp).
obsctl_module(obsctl_synth_run SOURCES synth_run.cpp synth_text.cpp
  DEPS obsctl_pipeline obsctl_bounds obsctl_sampled_check obsctl_firmware_build obsctl_codegen obsctl_io obsctl_spec obsctl_util)
