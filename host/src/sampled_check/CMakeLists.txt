# The sampled-data verdict of a design: the core certificate (sampled) run on the solve's
# gains and on the header's constants (io), with the certified rate range.
obsctl_module(obsctl_sampled_check SOURCES sampled_check.cpp sampled_text.cpp DEPS obsctl_sampled obsctl_codegen obsctl_io obsctl_synth obsctl_relax)
